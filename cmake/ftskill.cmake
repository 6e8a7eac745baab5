# Build helpers shared by every folder. Read docs/architecture.md first.

# Add every immediate sub-folder of DIR that has a CMakeLists.txt, in name order, so a new module
# or driver lands without editing its parent.
function(ftskill_add_module_dirs dir)
  file(GLOB children RELATIVE ${dir} ${dir}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${dir}/${child} AND EXISTS ${dir}/${child}/CMakeLists.txt)
      add_subdirectory(${dir}/${child})
    endif()
  endforeach()
endfunction()

# ftskill_firmware_module(NAME [SOURCES ...] [DEPENDS other-module ...] [EIGEN] [HOST_ONLY])
# Declares target fw_NAME. Includes are written from the firmware root ("sched/scheduler.hpp") and
# the platform root ("platform/clock.hpp"); nothing else is on the include path, so a firmware
# module cannot include a driver or a port header. DEPENDS names other firmware modules. EIGEN puts
# Eigen on the module's include path and on that of its users (ftskill_eigen: EIGEN_NO_MALLOC);
# only a module whose sources or headers include Eigen/ says it.
function(ftskill_firmware_module name)
  cmake_parse_arguments(M "HOST_ONLY;EIGEN" "" "SOURCES;DEPENDS" ${ARGN})
  if(M_HOST_ONLY AND NOT FTSKILL_HOST)
    return()
  endif()
  set(deps "")
  foreach(d ${M_DEPENDS})
    list(APPEND deps fw_${d})
  endforeach()
  if(M_EIGEN)
    list(APPEND deps ftskill_eigen)
  endif()
  if(M_SOURCES)
    add_library(fw_${name} STATIC ${M_SOURCES})
    target_include_directories(fw_${name} PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
    target_link_libraries(fw_${name} PUBLIC platform ${deps} PRIVATE ftskill_firmware_rules)
  else()
    add_library(fw_${name} INTERFACE)
    target_include_directories(fw_${name} INTERFACE ${PROJECT_SOURCE_DIR}/firmware)
    target_link_libraries(fw_${name} INTERFACE platform ${deps})
  endif()
  set_property(GLOBAL APPEND PROPERTY FTSKILL_FIRMWARE_MODULES fw_${name})
endfunction()

# ftskill_driver(NAME [SOURCES ...] [DEPENDS target ...] [EIGEN] [HOST_ONLY])
# Declares target drv_NAME. Drivers see the platform root, the drivers root and the public headers
# of the firmware modules they list in DEPENDS (as fw_core etc.). HOST_ONLY drivers (SocketCAN,
# Net F/T) are built only for the host and may use the OS and the C++ library freely; the others
# are board-capable, built with the firmware rules and held to firmware's header rule
# (cmake/check_layering.cmake reads the HOST_ONLY of this call). EIGEN as for a firmware module.
function(ftskill_driver name)
  cmake_parse_arguments(D "HOST_ONLY;EIGEN" "" "SOURCES;DEPENDS" ${ARGN})
  if(D_HOST_ONLY AND NOT FTSKILL_HOST)
    return()
  endif()
  set(deps ${D_DEPENDS})
  if(D_EIGEN)
    list(APPEND deps ftskill_eigen)
  endif()
  if(D_SOURCES)
    add_library(drv_${name} STATIC ${D_SOURCES})
    target_include_directories(drv_${name} PUBLIC ${PROJECT_SOURCE_DIR}/drivers)
    target_link_libraries(drv_${name} PUBLIC platform ${deps})
    if(NOT D_HOST_ONLY)
      target_link_libraries(drv_${name} PRIVATE ftskill_firmware_rules)
    else()
      target_link_libraries(drv_${name} PRIVATE ftskill_warnings)
    endif()
  else()
    add_library(drv_${name} INTERFACE)
    target_include_directories(drv_${name} INTERFACE ${PROJECT_SOURCE_DIR}/drivers)
    target_link_libraries(drv_${name} INTERFACE platform ${deps})
  endif()
endfunction()

# ftskill_add_cpputest(NAME SOURCES ... LINK ...)
# A CppUTest executable with one CTest entry per test (NAME.Group.Test), discovered after each
# build from `NAME -ln`, so ctest -R selects single tests.
function(ftskill_add_cpputest name)
  cmake_parse_arguments(T "" "" "SOURCES;LINK;LABELS" ${ARGN})
  # The contract handler is compiled into each executable so every library resolves to it.
  add_executable(${name} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/tests/main.cpp
                 ${PROJECT_SOURCE_DIR}/tests/support/contract_for_tests.cpp)
  target_link_libraries(${name} PRIVATE ${T_LINK} ftskill_test_support)
  set(list_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_tests.cmake)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DEXECUTABLE=$<TARGET_FILE:${name}> -DNAME=${name}
            -DOUTPUT=${list_file} "-DLABELS=${T_LABELS}"
            -P ${PROJECT_SOURCE_DIR}/cmake/cpputest_discover.cmake
    VERBATIM)
  if(NOT EXISTS ${list_file})
    # Until the suite is built, ctest sees no entries for it (rather than failing to include).
    file(WRITE ${list_file} "# ${name}: filled in after each build\n")
  endif()
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${list_file})
endfunction()
