# tests/: CppUTest suites mirroring the source tree (tests/firmware/sched tests firmware/sched, ...),
# shared doubles in tests/doubles, build-rule tests in tests/build, board tests in tests/target
# (run from the board build trees). Every sub-folder of tests/{firmware,drivers,ports,build} with a
# CMakeLists.txt is added automatically.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED cpputest)

add_library(ftskill_test_support STATIC doubles/mock_spi_bus.cpp doubles/flash_storage_fake.cpp)
target_include_directories(ftskill_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CPPUTEST_INCLUDE_DIRS})
# CppUTestExt before CppUTest when linking statically (docs/platform-facts.md, "CppUTest 4.0").
target_link_libraries(ftskill_test_support PUBLIC CppUTestExt CppUTest platform fw_core ftskill_warnings)

# ftskill_cli_test(NAME RC 0|nonzero|N ARGS ... [OUT regex] [FILE path FILE_MATCH regex])
# One test of the `ftskill` command-line contract, named cli.NAME: runs the program with ARGS and
# checks the exit status, the output and optionally a file it wrote (tests/ports/linux/cli_expect.cmake).
function(ftskill_cli_test name)
  cmake_parse_arguments(C "" "RC;OUT;FILE;FILE_MATCH" "ARGS" ${ARGN})
  set(extra "")
  if(C_FILE)
    list(APPEND extra -DEXPECT_FILE=${C_FILE} "-DFILE_MATCH=${C_FILE_MATCH}")
  endif()
  if(DEFINED C_OUT)
    list(APPEND extra "-DEXPECT_OUT=${C_OUT}")
  endif()
  string(REPLACE ";" "|" args "$<TARGET_FILE:ftskill>;${C_ARGS}")
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${args}" -DEXPECT_RC=${C_RC} ${extra}
            -P ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
endfunction()

foreach(area firmware drivers ports build)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area})
    ftskill_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/${area})
  endif()
endforeach()

# Host figures of the QEMU benchmarks that have no host bench of their own.
add_subdirectory(bench/controller)
