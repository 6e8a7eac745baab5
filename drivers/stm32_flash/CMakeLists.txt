# STM32F4 flash controller as platform Storage over sectors 10 and 11. Header-only template over
# the bus (MmioBus on the board, a fake register block in tests/drivers/stm32_flash).
ftskill_driver(stm32_flash DEPENDS fw_core drv_stm32f405_map)
