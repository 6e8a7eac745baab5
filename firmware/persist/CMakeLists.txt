# Two-slot, versioned, CRC-checked image over platform Storage (persist.hpp, header-only) and the
# log-structured store of every image kind (record_store.hpp). See both headers.
ftskill_firmware_module(persist SOURCES record_store.cpp DEPENDS core)
