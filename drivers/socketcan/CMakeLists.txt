ftskill_driver(socketcan SOURCES socketcan.cpp HOST_ONLY)
