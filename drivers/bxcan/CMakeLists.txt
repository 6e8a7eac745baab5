ftskill_driver(bxcan SOURCES bxcan.cpp DEPENDS fw_core drv_stm32f405_map)
