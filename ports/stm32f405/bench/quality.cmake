# bench-quality.elf: one evaluation of the quality evaluator (default table, four rules a system,
# all 75 rules) and one rules-image load. Its pass criterion (selfcheck, the 3,000-instruction
# goal) is with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_quality)
