# firmware/config: the board's configuration record (docs/config.md).
ftskill_firmware_module(config SOURCES board_config.cpp field_text.cpp DEPENDS core ft skill proto)
