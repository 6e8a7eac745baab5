# bench-artmap.elf: one Fuzzy ARTMAP prediction and one learning step at 16/64/256 categories.
# Its pass criterion (selfcheck, prediction goal) is with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_artmap drv_stm32_flash)
