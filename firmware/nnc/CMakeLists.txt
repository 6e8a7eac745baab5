# Seed 000's neural network controller as a strategy of the board: the controller (skill) on the
# Fuzzy ARTMAP, the fuzzy rules and the knowledge base, with its persisted knowledge. nnc_strategy.hpp.
ftskill_firmware_module(nnc SOURCES nnc_strategy.cpp DEPENDS core skill artmap fuzzy kb persist)
