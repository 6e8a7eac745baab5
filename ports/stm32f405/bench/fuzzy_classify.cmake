# The fuzzy classifier benchmark links firmware/fuzzy. Its fail criterion (the per-classification
# goal) is with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_fuzzy)
