# Host throughput of SLCAN parsing, capture writing and decoding (frames/s). The ctest entry is a
# short smoke run; full run: build/host/bin/can_host_bench 2000000 /tmp (docs/performance.md).
add_executable(can_host_bench can_host_bench.cpp ${PROJECT_SOURCE_DIR}/ports/linux/contract_host.cpp)
target_link_libraries(can_host_bench PRIVATE ftskill_canio drv_slcan fw_proto ftskill_warnings)
add_test(NAME bench.can.host_smoke COMMAND can_host_bench 20000 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(bench.can.host_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "bench slcan.parse frames_per_s=[0-9]+ frames=[0-9]+ ok=([0-9]+).*bench codec.decode frames_per_s=[0-9]+ frames=20000 ok=20000")
