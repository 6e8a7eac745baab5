ftskill_firmware_module(core SOURCES text_writer.cpp crc.cpp fault.cpp)
