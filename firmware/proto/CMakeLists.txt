ftskill_firmware_module(proto SOURCES messages.cpp e2e.cpp board_link.cpp fault_wire.cpp DEPENDS core)
