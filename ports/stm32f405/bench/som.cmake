# bench-som.elf: one best match of the self-organizing map at 22 x 15 x 6 and 32 x 32 x 8, and
# its training calls. Its pass criterion (selfcheck, the monitoring-step goal) is with the test,
# in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_som)
