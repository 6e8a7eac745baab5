ftskill_firmware_module(sched SOURCES scheduler.cpp DEPENDS core)
