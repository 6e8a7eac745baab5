ftskill_add_cpputest(test_kb_json SOURCES kb_json_test.cpp LINK ftskill_kb_json fw_kb)
