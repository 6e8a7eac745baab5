# bench-ft_pipeline.elf: the whole F/T pipeline per sample (firmware/ft).
set(BENCH_LINK fw_ft)
# Instruction counts are exact under -icount: hold the goal (< 2,000 per sample) as the pass
# criterion. Deferred because the test is added after this snippet is read.
cmake_language(DEFER CALL set_tests_properties board.bench.ft_pipeline PROPERTIES
  PASS_REGULAR_EXPRESSION "bench ft\\.pipeline_per_sample instructions_per_op=1?[0-9]?[0-9][0-9]\\.[0-9] ")
