# SPI1 of the STM32F405 as a platform SpiBus (the ADS131M06 front end of the board image).
# Board only: it drives absolute register addresses, which do not exist on the host.
if(NOT FTSKILL_BOARD)
  return()
endif()
ftskill_driver(stm32_spi1 SOURCES stm32_spi1.cpp DEPENDS drv_stm32f405_map)
