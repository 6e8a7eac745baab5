# Host benchmark of the whole F/T pipeline (ns per sample). Built with the tests; the ctest entry
# is a short smoke run. Full run: build/host/bin/ft_pipeline_bench 2000000 (docs/performance.md).
if(TARGET ft_pipeline_bench)
  return()  # already added (tests/firmware/ft adds it while tests/bench is not walked)
endif()
add_executable(ft_pipeline_bench ft_pipeline_bench.cpp)
target_link_libraries(ft_pipeline_bench PRIVATE fw_ft ftskill_warnings)
add_test(NAME bench.ft.pipeline_smoke COMMAND ft_pipeline_bench 20000)
set_tests_properties(bench.ft.pipeline_smoke PROPERTIES PASS_REGULAR_EXPRESSION "bench ft.pipeline ns_per_sample=[0-9.]+ samples=20000 valid=[1-9]")
