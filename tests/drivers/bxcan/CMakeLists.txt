ftskill_add_cpputest(test_bxcan SOURCES bxcan_test.cpp LINK drv_bxcan)
