# Host benchmark of the simulated cell: physics steps per second and insertions per second on one
# core, with the naive rule controller (no firmware), per peg. The ctest entry is a short smoke
# run; the full run is `sim_bench 20` (docs/experiments.md, docs/performance.md).
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE ftskill_sim ftskill_warnings)
add_test(NAME bench.sim.rule_insertions_smoke COMMAND sim_bench 1)
set_tests_properties(bench.sim.rule_insertions_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "bench sim.square steps_per_s=[0-9]+ insertions_per_s=[0-9.]+ success=4/4")
