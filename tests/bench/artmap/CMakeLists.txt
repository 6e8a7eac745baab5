# Host nanoseconds for one Fuzzy ARTMAP prediction and one learning step at 16/64/256 categories,
# the same network states as the QEMU benchmark (ports/stm32f405/bench/artmap.hpp).
#   /work/build/bin/bench_artmap            full run (figures for docs/performance.md)
#   ctest -R bench.artmap                   short smoke run
add_executable(bench_artmap artmap_bench.cpp)
target_include_directories(bench_artmap PRIVATE ${PROJECT_SOURCE_DIR}/ports/stm32f405/bench)
target_link_libraries(bench_artmap PRIVATE fw_artmap ftskill_warnings)
add_test(NAME bench.artmap.host_smoke COMMAND bench_artmap --quick)
set_tests_properties(bench.artmap.host_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "bench artmap\\.learn\\.categories_256 ns_per_op=[0-9]+")
