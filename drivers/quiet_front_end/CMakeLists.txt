# A quiet F/T front end: zero load, one sample a millisecond of a clock (the QEMU smoke image,
# whose machine has no SPI ADC). Header-only, board-capable.
ftskill_driver(quiet_front_end)
