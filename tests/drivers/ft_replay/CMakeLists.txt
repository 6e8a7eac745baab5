ftskill_add_cpputest(test_ft_replay SOURCES ft_replay_test.cpp ft_config_test.cpp LINK drv_ft_replay fw_ft)
