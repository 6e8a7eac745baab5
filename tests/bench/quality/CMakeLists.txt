# Host benchmark: the board's quality evaluator against the fuzzylite 6 chain (added from
# tests/firmware/quality, which finds fuzzylite).
add_executable(quality_bench quality_bench.cpp)
target_include_directories(quality_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/firmware/quality)
target_link_libraries(quality_bench PRIVATE fw_quality PkgConfig::FUZZYLITE ftskill_warnings)
# A short smoke run: the two agree and the board code is clearly faster (the full figure, with the
# goal of 20x, is measured by hand: docs/performance.md "Quality evaluator").
add_test(NAME bench.quality.host_smoke COMMAND quality_bench --inputs 2000 --rounds 3 --min-speedup 5)
set_tests_properties(bench.quality.host_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "speedup=[0-9.]+ \\(goal >= 20\\) max_difference=[0-9.e-]+ \\(goal < 1e-3\\)")
