# Seed 004's two-layer fuzzy assembly-quality evaluator (quality.hpp) and its rules image
# (quality_image.hpp). Single-precision float on purpose: docs/compliance.md, "Arithmetic".
ftskill_firmware_module(quality SOURCES quality.cpp quality_image.cpp DEPENDS core)
