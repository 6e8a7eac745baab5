# bench-secoc.elf: AES-128-CMAC from mbedTLS (built from its sources, cmake/mbedtls.cmake) and the
# SecOC verifier on the board: RFC 4493's vectors, the crypto memory, instructions per MAC and per
# verified frame. Its pass and fail criteria are with the test, in tests/target/CMakeLists.txt.
set(BENCH_LINK fw_secoc)
