ftskill_add_cpputest(test_kb SOURCES kb_test.cpp LINK fw_kb)
