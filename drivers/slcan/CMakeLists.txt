# Lawicel SLCAN over a serial port: the host end (SlcanBus) and the adapter end (SlcanAdapter).
# Board-capable: the QEMU image carries its CAN traffic this way on a USART.
ftskill_driver(slcan SOURCES slcan_codec.cpp slcan.cpp DEPENDS fw_core)
