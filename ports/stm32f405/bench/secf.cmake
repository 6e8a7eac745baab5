# bench-secf.elf: one control period of the contact-formation skill (classifier + event trigger +
# supervisory state machine) at 32 and 128 (full) classifier categories. Its goal (under 10,000
# instructions at 128 categories) is with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_secf)
