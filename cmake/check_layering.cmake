# The dependency rule of ../shared/DESIGN.md §2, checked on the sources at configure time.
#
#   platform/  includes nothing of ours but platform/ headers
#   firmware/  includes platform/ and firmware/ only; no vendor or OS headers
#   drivers/   never includes ports/
# Relative includes that climb out of a folder ("../") are refused everywhere outside tests/.
#
# Used two ways: include()d by the top-level CMakeLists.txt (ROOT = the source tree), and run as
# `cmake -DROOT=DIR -P check_layering.cmake` by the layering test on a tree with a violation.
# Fails with FATAL_ERROR naming file, line and rule.

cmake_policy(SET CMP0057 NEW)  # if(IN_LIST) in script mode

function(ftskill_check_layering root_in)
  get_filename_component(root "${root_in}" ABSOLUTE)
  set(violations "")
  # Folder names of drivers and ports: a firmware include that starts with one names a driver.
  file(GLOB outer_dirs LIST_DIRECTORIES true RELATIVE ${root}/drivers ${root}/drivers/*)
  file(GLOB port_dirs LIST_DIRECTORIES true RELATIVE ${root}/ports ${root}/ports/*)
  list(APPEND outer_dirs ${port_dirs})
  file(GLOB fw_dirs LIST_DIRECTORIES true RELATIVE ${root}/firmware ${root}/firmware/*)
  foreach(layer platform firmware drivers)
    file(GLOB_RECURSE files ${root}/${layer}/*.hpp ${root}/${layer}/*.h ${root}/${layer}/*.cpp ${root}/${layer}/*.c)
    foreach(f ${files})
      file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
      foreach(line ${lines})
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" inc "${line}")
        set(bad "")
        if(inc MATCHES "\\.\\./")
          set(bad "relative include that leaves its folder")
        elseif(layer STREQUAL "platform" AND inc MATCHES "^(firmware|drivers|ports)/")
          set(bad "platform/ depends on nothing")
        elseif(layer STREQUAL "firmware" AND inc MATCHES "(^|/)(drivers|ports)/")
          set(bad "firmware/ cannot include drivers/ or ports/")
        elseif(layer STREQUAL "firmware" AND inc MATCHES "^([^/]+)/")
          set(first ${CMAKE_MATCH_1})
          if(first IN_LIST outer_dirs AND NOT first IN_LIST fw_dirs)
            set(bad "firmware/ cannot include drivers/ or ports/")
          endif()
        elseif(layer STREQUAL "firmware" AND inc MATCHES "^(stm32|core_cm|cmsis|unistd\\.h|pthread\\.h|sys/|fcntl\\.h|termios\\.h|iostream|thread|mutex|vector|string$|map$|functional|memory$)")
          set(bad "firmware/ uses no vendor, OS or heap-using headers")
        elseif(layer STREQUAL "drivers" AND inc MATCHES "(^|/)ports/")
          set(bad "drivers/ cannot include ports/")
        endif()
        if(bad)
          file(RELATIVE_PATH rel ${root} ${f})
          list(APPEND violations "${rel}: #include \"${inc}\": ${bad}")
        endif()
      endforeach()
    endforeach()
  endforeach()
  if(violations)
    string(REPLACE ";" "\n  " text "${violations}")
    message(FATAL_ERROR "ftskill dependency rule violated (docs/architecture.md):\n  ${text}")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND DEFINED ROOT)
  ftskill_check_layering(${ROOT})
  message(STATUS "dependency rule holds in ${ROOT}")
endif()
