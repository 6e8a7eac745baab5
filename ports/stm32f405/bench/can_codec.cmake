# bench-can_codec.elf: CAN frame encode/decode and SLCAN line format/parse (instructions per op).
# Its pass and fail criteria (selfcheck, goals) are with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_proto drv_slcan)
