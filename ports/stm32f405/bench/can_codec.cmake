# bench-can_codec.elf: CAN frame encode/decode and SLCAN line format/parse (instructions per op).
set(BENCH_LINK fw_proto drv_slcan)
# Pass: every frame decoded (selfcheck). Fail: a codec figure at or over 400 instructions, or an
# SLCAN figure at or over 600 (goals in docs/performance.md, "## CAN protocol").
cmake_language(DEFER CALL set_tests_properties board.bench.can_codec PROPERTIES
  PASS_REGULAR_EXPRESSION "bench can.selfcheck failures=0"
  FAIL_REGULAR_EXPRESSION "bench can\\.[a-z_.]+ instructions_per_op=([4-9][0-9][0-9]|[0-9][0-9][0-9][0-9]+)\\.;bench slcan\\.[a-z_.0-9]+ instructions_per_op=([6-9][0-9][0-9]|[0-9][0-9][0-9][0-9]+)\\.")
