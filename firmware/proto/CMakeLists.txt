ftskill_firmware_module(proto SOURCES messages.cpp e2e.cpp DEPENDS core)
