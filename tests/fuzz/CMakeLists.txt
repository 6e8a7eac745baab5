# Fuzz targets (clang libFuzzer). Every tests/fuzz/fuzz_NAME.cpp is a target; the project sources it
# needs are listed in fuzz_NAME.sources; seeds may go in corpus/NAME/. Each becomes the ctest
# `fuzz.NAME`: build with clang++ (-fsanitize=fuzzer,address,undefined) and a short fixed-count
# run (FTSKILL_FUZZ_RUNS, default 100000, seed 1). The host preset compiles with gcc, so the test
# drives clang++ itself (run_fuzz.cmake). A longer run: see docs/performance.md "## CAN protocol".
find_program(FTSKILL_CLANGXX NAMES clang++ clang++-14)
set(FTSKILL_FUZZ_RUNS 100000 CACHE STRING "libFuzzer -runs for the fuzz.* tests")
file(GLOB fuzz_targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_targets})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${stem})
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_COMMAND} -DNAME=${name} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}
            -DCLANGXX=${FTSKILL_CLANGXX} -DRUNS=${FTSKILL_FUZZ_RUNS} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600 LABELS fuzz)
endforeach()
