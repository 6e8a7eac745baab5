# Fuzzy ARTMAP, header-only (templates sized at compile time). See artmap.hpp.
ftskill_firmware_module(artmap DEPENDS core)
