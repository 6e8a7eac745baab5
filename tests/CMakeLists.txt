# tests/: CppUTest suites mirroring the source tree (tests/firmware/sched tests firmware/sched, ...),
# shared doubles in tests/doubles, build-rule tests in tests/build, board tests in tests/target
# (run from the board build trees). Every sub-folder of tests/{firmware,drivers,ports,build} with a
# CMakeLists.txt is added automatically.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED cpputest)

add_library(ftskill_test_support STATIC doubles/mock_spi_bus.cpp doubles/flash_storage_fake.cpp)
target_include_directories(ftskill_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CPPUTEST_INCLUDE_DIRS})
# CppUTestExt before CppUTest when linking statically (../shared/notes/toolchain.md).
target_link_libraries(ftskill_test_support PUBLIC CppUTestExt CppUTest platform fw_core ftskill_warnings)

foreach(area firmware drivers ports build)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area})
    ftskill_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/${area})
  endif()
endforeach()
