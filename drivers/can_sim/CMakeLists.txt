# The in-process CAN bus of the simulation (deterministic, no threads). No OS use, so it also
# builds for the board, where it serves loop-back tests.
ftskill_driver(can_sim SOURCES can_sim.cpp DEPENDS fw_core)
