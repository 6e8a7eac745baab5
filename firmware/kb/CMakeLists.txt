ftskill_firmware_module(kb SOURCES kb.cpp DEPENDS core)
