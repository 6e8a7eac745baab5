# The fuzzy classifier benchmark links firmware/fuzzy.
set(BENCH_LINK fw_fuzzy)
