# Tests of firmware/fuzzy: the seed's membership code and rules, fixed point against a double
# reference, the frame check against a chamfer contact model, and fuzzylite 6 as the oracle.
ftskill_add_cpputest(test_fuzzy SOURCES fuzzy_test.cpp chamfer_contact_test.cpp normalisation_test.cpp LINK fw_fuzzy fw_ft)

# fuzzylite 6 (Debian libfuzzylite-dev) as the oracle.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
ftskill_add_cpputest(test_fuzzy_oracle SOURCES fuzzylite_oracle_test.cpp LINK fw_fuzzy PkgConfig::FUZZYLITE)

# The host benchmark against fuzzylite lives in tests/bench/fuzzy (tests/ adds only firmware,
# drivers, ports and build folders by itself).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/fuzzy ${CMAKE_CURRENT_BINARY_DIR}/bench)
