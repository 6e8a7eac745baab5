ftskill_firmware_module(app SOURCES application.cpp DEPENDS core sched)
