ftskill_add_cpputest(test_core SOURCES text_writer_test.cpp crc_test.cpp motion_unorm_test.cpp bytes_test.cpp hex_test.cpp ring_test.cpp vocabulary_test.cpp LINK fw_core)
