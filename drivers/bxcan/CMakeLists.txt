ftskill_driver(bxcan SOURCES bxcan.cpp)
