ftskill_firmware_module(app SOURCES application.cpp DEPENDS core sched skill ft fuzzy kb artmap proto persist)
