# A board driven in lockstep by a host over one serial link: the link codec and the board's clock,
# F/T front end and CAN port fed by it. Board-capable: the QEMU lockstep image runs it on USART2;
# the host simulation runs the same classes (both through ports/lockstep_board).
ftskill_driver(lockstep SOURCES lockstep.cpp DEPENDS drv_slcan fw_core)
