ftskill_firmware_module(fuzzy SOURCES fuzzy.cpp DEPENDS core)
