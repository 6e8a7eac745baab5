ftskill_add_cpputest(test_skill SOURCES controller_test.cpp LINK fw_skill)
