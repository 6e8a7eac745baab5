ftskill_add_cpputest(test_sched SOURCES scheduler_test.cpp LINK fw_sched)
