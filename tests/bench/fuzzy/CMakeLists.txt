# Host benchmark: the board's fuzzy classifier against fuzzylite 6 (added from tests/firmware/fuzzy).
add_executable(fuzzy_bench fuzzy_bench.cpp)
target_include_directories(fuzzy_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/firmware/fuzzy)
target_link_libraries(fuzzy_bench PRIVATE fw_fuzzy PkgConfig::FUZZYLITE ftskill_warnings)
# A short smoke run: the two agree and the board code is clearly faster (the full figure, with the
# goal of 20x, is measured by hand: docs/performance.md "Fuzzy classifier").
add_test(NAME bench.fuzzy.host_smoke COMMAND fuzzy_bench --inputs 2000 --rounds 3 --min-speedup 5)
set_tests_properties(bench.fuzzy.host_smoke PROPERTIES PASS_REGULAR_EXPRESSION "speedup=[0-9.]+ \\(goal >= 20\\) disagreements=0")
