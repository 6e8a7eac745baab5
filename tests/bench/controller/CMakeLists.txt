# Host nanoseconds for the controller's whole decision (filtered sample -> queued CAN frame): the
# QEMU benchmark's own source (ports/stm32f405/bench/controller.cpp) on a host clock.
#   build/host/bin/bench_controller        figures for docs/performance.md
#   ctest -R bench.controller              the same run as a smoke test (it is short)
add_executable(bench_controller ${PROJECT_SOURCE_DIR}/ports/stm32f405/bench/controller.cpp host_bench_main.cpp)
target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/ports/stm32f405/bench)
target_link_libraries(bench_controller PRIVATE fw_app fw_skill fw_fuzzy fw_proto ftskill_warnings)
add_test(NAME bench.controller.host_smoke COMMAND bench_controller)
set_tests_properties(bench.controller.host_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "bench controller\\.[a-z_]*learn[a-z_0-9]*256[a-z_0-9]* ns_per_op=[0-9.]+.*bench complete")
