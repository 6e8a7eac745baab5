# Self-organizing map (seed 003): the map is header only (templates sized at compile time, see
# som.hpp); the board image's header reading and writing is som_image.cpp; the contact-state
# monitor on the board is som_monitor.cpp, its regions' timing windows som_timing.cpp.
ftskill_firmware_module(som SOURCES som_image.cpp som_monitor.cpp som_timing.cpp DEPENDS core)
# The monitor's map capacity (som_monitor.hpp, BoardMap): the board image and the host reserve
# 32 x 32 x 8 (17,528 B); the QEMU images, whose lockstep RAM budget is tighter, the seed's
# 22 x 15 x 6 (4,416 B). docs/som.md, "The monitor on the board".
if(FTSKILL_TARGET STREQUAL "netduinoplus2")
  target_compile_definitions(fw_som PUBLIC FTSKILL_SOM_MAX_WIDTH=22 FTSKILL_SOM_MAX_HEIGHT=15 FTSKILL_SOM_MAX_INPUTS=6)
endif()
