# File-backed Storage: flash semantics, geometry checks, persistence across reopen, persist over it.
ftskill_add_cpputest(test_file_storage SOURCES file_storage_test.cpp LINK drv_file_storage fw_persist)
target_compile_definitions(test_file_storage PRIVATE FTSKILL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
