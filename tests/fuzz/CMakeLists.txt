# Fuzz targets. Every tests/fuzz/fuzz_NAME.cpp defines LLVMFuzzerTestOneInput and is declared below
# with the project libraries it exercises; seeds may go in corpus/NAME/. Each is the executable
# fuzz_NAME and the ctest `fuzz.NAME`, a fixed-count run (FTSKILL_FUZZ_RUNS, default 100000,
# seed 1, inputs up to 256 bytes), built one of two ways:
#   - in the host and host-asan builds (gcc), linked with smoke_main.cpp: the corpus files and
#     FTSKILL_FUZZ_RUNS seeded random inputs, no coverage feedback (under ASan+UBSan in host-asan);
#   - in the fuzz preset (clang, FTSKILL_FUZZ=ON), linked with libFuzzer
#     (-fsanitize=fuzzer,address,undefined, the libraries it links compiled with
#     -fsanitize=fuzzer-no-link): coverage-guided, new inputs go to a scratch corpus in the build
#     tree. `cmake --build --preset fuzz` builds only these targets (ftskill_fuzzers).
# A longer search: build/fuzz/bin/fuzz_NAME -max_total_time=600 build/fuzz/tests/fuzz/corpus_NAME
# tests/fuzz/corpus/NAME (docs/performance.md "## CAN protocol").
set(FTSKILL_FUZZ_RUNS 100000 CACHE STRING "Inputs each fuzz.* test runs (libFuzzer -runs)")
add_custom_target(ftskill_fuzzers)

# ftskill_fuzz_target(NAME LINK target ...): tests/fuzz/fuzz_NAME.cpp against the LINK libraries.
function(ftskill_fuzz_target name)
  cmake_parse_arguments(F "" "" "LINK" ${ARGN})
  set(exe fuzz_${name})
  add_executable(${exe} fuzz_${name}.cpp support.cpp)
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${exe} PRIVATE ${F_LINK} ftskill_warnings)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  file(MAKE_DIRECTORY ${scratch})
  set(corpora ${scratch})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    list(APPEND corpora ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  if(FTSKILL_FUZZ)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${exe} PRIVATE smoke_main.cpp)
  endif()
  add_dependencies(ftskill_fuzzers ${exe})
  # The same command line for both: the smoke main reads libFuzzer's options.
  add_test(NAME fuzz.${name}
    COMMAND ${exe} -runs=${FTSKILL_FUZZ_RUNS} -seed=1 -max_len=256 ${corpora}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600 LABELS fuzz)
endfunction()

ftskill_fuzz_target(can_frame_decoder LINK fw_proto)     # firmware/proto decode_any
ftskill_fuzz_target(slcan_line_parser LINK drv_slcan)    # drivers/slcan codec and adapter
ftskill_fuzz_target(candump LINK ftskill_capture)        # ports/linux/capture: candump and analysis
ftskill_fuzz_target(dbc LINK ftskill_capture)            # the DBC reader
ftskill_fuzz_target(pcap LINK ftskill_capture)           # the pcap reader
ftskill_fuzz_target(pcapng LINK ftskill_capture)         # the pcapng reader
