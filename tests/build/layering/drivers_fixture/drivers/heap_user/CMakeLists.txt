# fixture: a board-capable driver (no HOST_ONLY)
ftskill_driver(heap_user SOURCES heap_user.cpp)
