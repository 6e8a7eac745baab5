# Tests of firmware/quality: memberships, rules, the centroid and its edges, the table checks and
# the rules image; and fuzzylite 6 as the oracle (three engines chained, fuzzylite_chain.hpp).
ftskill_add_cpputest(test_quality SOURCES quality_test.cpp LINK fw_quality)

# fuzzylite 6 (Debian libfuzzylite-dev) as the oracle.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
ftskill_add_cpputest(test_quality_oracle SOURCES fuzzylite_oracle_test.cpp LINK fw_quality PkgConfig::FUZZYLITE)

# The host benchmark against the fuzzylite chain lives in tests/bench/quality.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/quality ${CMAKE_CURRENT_BINARY_DIR}/bench)
