# A board driven in lockstep by a host over one serial link (issue 9): the link codec, the board's
# clock, F/T front end and CAN port fed by it, and a RAM flash. Board-capable: the QEMU lockstep
# image runs it on USART2; the host simulation runs the same classes.
ftskill_driver(lockstep SOURCES lockstep.cpp DEPENDS drv_slcan fw_core)
