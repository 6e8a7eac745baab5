ftskill_add_cpputest(test_can_sim SOURCES can_sim_test.cpp LINK drv_can_sim)
