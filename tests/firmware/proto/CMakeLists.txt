ftskill_add_cpputest(test_proto SOURCES dbc_test.cpp messages_test.cpp e2e_test.cpp board_link_test.cpp LINK fw_proto drv_can_sim)
target_compile_definitions(test_proto PRIVATE FTSKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
