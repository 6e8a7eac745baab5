ftskill_add_cpputest(test_slcan SOURCES slcan_test.cpp LINK drv_slcan drv_can_sim)
