# tests/ports/linux_capture: the capture analyser (ports/linux/capture) and `ftskill capture`.
#   test_capture.*           unit tests: candump/pcap/pcapng readers, DBC, analysis
#   cli.capture.*            the command-line contract (exit codes, messages, JSON/CSV/plots)
#   interop.capture.*        captures written by other tools (tests/interop/capture)
#   bench.capture.smoke      a small run of the benchmark (tests/bench/capture)
ftskill_add_cpputest(test_capture
  SOURCES candump_test.cpp pcap_test.cpp dbc_test.cpp analysis_test.cpp bus_test.cpp
  LINK ftskill_capture fw_proto)
target_compile_definitions(test_capture PRIVATE FTSKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake)
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/interop/capture ${CMAKE_CURRENT_BINARY_DIR}/interop)
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/capture ${CMAKE_CURRENT_BINARY_DIR}/bench)
