# Self-organizing map (seed 003): the map is header only (templates sized at compile time, see
# som.hpp); the board image's header reading and writing is som_image.cpp.
ftskill_firmware_module(som SOURCES som_image.cpp DEPENDS core)
