# bench-ft_pipeline.elf: the whole F/T pipeline per sample (firmware/ft).
# Its pass criterion (the per-sample goal) is with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_ft)
