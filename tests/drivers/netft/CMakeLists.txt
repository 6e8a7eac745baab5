ftskill_add_cpputest(test_netft SOURCES netft_test.cpp LINK drv_netft fw_ft)
