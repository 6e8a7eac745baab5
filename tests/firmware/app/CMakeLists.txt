ftskill_add_cpputest(test_app SOURCES application_test.cpp LINK fw_app)
