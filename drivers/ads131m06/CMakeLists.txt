# drivers/ads131m06: the board's F/T front end (TI ADS131M06 on SPI). Board-capable: no heap.
ftskill_driver(ads131m06 SOURCES ads131m06.cpp DEPENDS fw_core)
