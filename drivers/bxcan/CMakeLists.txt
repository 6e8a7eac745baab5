ftskill_driver(bxcan SOURCES bxcan.cpp DEPENDS drv_stm32f405_map)
