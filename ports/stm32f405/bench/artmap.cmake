# bench-artmap.elf: one Fuzzy ARTMAP prediction and one learning step at 16/64/256 categories.
set(BENCH_LINK fw_artmap drv_stm32_flash)
# Pass criteria: the packed overlap equals the scalar one (selfcheck), and the goal holds:
# prediction < 20,000 instructions at 256 categories.
cmake_language(DEFER CALL set_tests_properties board.bench.artmap PROPERTIES
  PASS_REGULAR_EXPRESSION "bench artmap\\.selfcheck mismatches=0 .*bench artmap\\.predict\\.categories_256 instructions_per_op=(1[0-9][0-9][0-9][0-9]|[0-9]?[0-9]?[0-9]?[0-9])\\.[0-9] ")
