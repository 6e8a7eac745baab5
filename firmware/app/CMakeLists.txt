ftskill_firmware_module(app SOURCES application.cpp cell_config.cpp stored_configuration.cpp DEPENDS core sched nnc ft proto persist config)
# F/T acquisition rate of the application: 1 kHz default, up to 8 kHz.
set(FTSKILL_FT_RATE_HZ 1000 CACHE STRING "F/T acquisition rate in Hz: 1000, 2000, 4000 or 8000")
set_property(CACHE FTSKILL_FT_RATE_HZ PROPERTY STRINGS 1000 2000 4000 8000)
target_compile_definitions(fw_app PUBLIC FTSKILL_FT_RATE_HZ=${FTSKILL_FT_RATE_HZ})
