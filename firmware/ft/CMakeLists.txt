# firmware/ft: the F/T acquisition path (docs/ft-pipeline.md).
ftskill_firmware_module(ft
  SOURCES calibration.cpp filter.cpp frames.cpp tare.cpp health.cpp pipeline.cpp acquisition.cpp
  DEPENDS core)
