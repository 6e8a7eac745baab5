ftskill_add_cpputest(test_secoc SOURCES cmac_test.cpp authenticator_test.cpp LINK fw_secoc)
