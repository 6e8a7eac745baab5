# USART2 of the STM32F405 as a platform SerialPort (the QEMU images' SLCAN and lockstep link).
# Board only: it drives absolute register addresses, which do not exist on the host.
if(NOT FTSKILL_BOARD)
  return()
endif()
ftskill_driver(stm32_usart2 SOURCES stm32_usart2.cpp DEPENDS drv_stm32f405_map)
