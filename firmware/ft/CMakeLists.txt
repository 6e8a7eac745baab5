# firmware/ft: the F/T acquisition path (docs/ft-pipeline.md).
ftskill_firmware_module(ft EIGEN
  SOURCES calibration.cpp filter.cpp frames.cpp tare.cpp health.cpp pipeline.cpp acquisition.cpp
  DEPENDS core)
# Per-sample code at -O2 on the board too (the image is -Os): keeps the pipeline under its
# 2,000-instruction budget (docs/performance.md, F/T acquisition).
if(FTSKILL_BOARD)
  target_compile_options(fw_ft PRIVATE -O2)
endif()
