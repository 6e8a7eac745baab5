# The STM32F405's memory map: every register address the board's drivers and port use, in one
# header. Header-only; board-capable (the host build sees it too, so the drivers that use it
# compile there).
ftskill_driver(stm32f405_map)
