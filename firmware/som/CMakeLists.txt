# Self-organizing map (seed 003), header-only (templates sized at compile time). See som.hpp.
ftskill_firmware_module(som DEPENDS core)
