# Two-slot, versioned, CRC-checked image over platform Storage. Header-only. See persist.hpp.
ftskill_firmware_module(persist DEPENDS core)
