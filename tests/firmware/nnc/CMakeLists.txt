ftskill_add_cpputest(test_nnc SOURCES nnc_strategy_test.cpp LINK fw_nnc)
