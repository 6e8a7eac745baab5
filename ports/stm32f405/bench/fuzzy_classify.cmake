# The fuzzy classifier benchmark links firmware/fuzzy. Its test fails when any classification
# figure reaches 1,000 instructions (issue 5's goal); deferred because the test is added after
# this file is included.
set(BENCH_LINK fw_fuzzy)
cmake_language(DEFER CALL set_tests_properties board.bench.fuzzy_classify PROPERTIES
  FAIL_REGULAR_EXPRESSION "bench fuzzy\\.classify\\.[a-z_]+ instructions_per_op=[0-9][0-9][0-9][0-9]")
