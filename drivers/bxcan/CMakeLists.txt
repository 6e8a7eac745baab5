ftskill_driver(bxcan SOURCES bxcan.cpp DEPENDS fw_core)
