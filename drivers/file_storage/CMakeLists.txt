# File-backed Storage with NOR-flash semantics for the host port (HOST_ONLY). See file_storage.hpp.
ftskill_driver(file_storage SOURCES file_storage.cpp HOST_ONLY)
