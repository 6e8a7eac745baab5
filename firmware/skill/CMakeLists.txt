ftskill_firmware_module(skill SOURCES controller.cpp DEPENDS core)
