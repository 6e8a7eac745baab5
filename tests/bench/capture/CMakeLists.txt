# tests/bench/capture: `ftskill capture` on every capture format (candump log and screen, pcap and
# pcapng of link types 227, 113, 276) against python-can's log reader and tshark's field export on
# the same capture. The suite runs a small smoke (20 insertions, ~45 k frames, no goal: tool
# start-up dominates); the full run (>= 1 M frames, beside a build of the previous program) is
# documented in docs/performance.md:
#   tests/bench/capture/bench_capture.sh build/host/bin/ftskill 450 /tmp/ftskill-bench-capture 10 PREVIOUS
add_test(NAME bench.capture.smoke
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bench_capture.sh $<TARGET_FILE:ftskill> 20 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(bench.capture.smoke PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "ftskill capture vs python-can read: [0-9.]+x faster")
