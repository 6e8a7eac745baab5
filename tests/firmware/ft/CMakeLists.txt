ftskill_add_cpputest(test_ft
  SOURCES calibration_test.cpp filter_test.cpp frames_test.cpp tare_test.cpp pipeline_test.cpp acquisition_test.cpp
  LINK fw_ft fw_sched)
# The host benchmark lives in tests/bench/ft; tests/CMakeLists.txt does not walk tests/bench (yet).
# Own binary dir, and tests/bench/ft returns early when already added, so both can coexist.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/ft ${CMAKE_CURRENT_BINARY_DIR}/bench)
