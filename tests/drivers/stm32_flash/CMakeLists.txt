# STM32F4 flash driver against a fake register block (RM0090 §3 rules), and persist over it.
ftskill_add_cpputest(test_stm32_flash SOURCES stm32_flash_test.cpp LINK drv_stm32_flash fw_persist)
