# The dependency rule (docs/architecture.md, "The dependency rule"), checked on the sources at
# configure time.
#
#   platform/  includes nothing of ours but platform/ headers
#   firmware/  includes platform/ and firmware/ only; no vendor, OS or heap-using headers
#   drivers/   never includes ports/; a board-capable driver (its ftskill_driver(...) call in
#              drivers/NAME/CMakeLists.txt has no HOST_ONLY) uses no vendor, OS or heap-using
#              headers either, as firmware/; a HOST_ONLY driver (SocketCAN, Net F/T) may
# Relative includes that climb out of a folder ("../") are refused everywhere outside tests/.
#
# Used two ways: include()d by the top-level CMakeLists.txt (ROOT = the source tree), and run as
# `cmake -DROOT=DIR -P check_layering.cmake` by the layering test on a tree with a violation.
# Fails with FATAL_ERROR naming file, line and rule.

cmake_policy(SET CMP0057 NEW)  # if(IN_LIST) in script mode

# Headers that use the heap or the OS, or that come from a vendor; refused in firmware/ and in
# board-capable drivers. Our own headers ("stm32_flash/stm32_flash.hpp") are never vendor headers.
set(FTSKILL_FORBIDDEN_HEADERS "^(stm32|core_cm|cmsis|unistd\\.h|pthread\\.h|sys/|fcntl\\.h|termios\\.h|iostream|thread|mutex|vector|string$|map$|functional|memory$)")

# Sets OUT to the driver folders under ROOT/drivers that can go on the board: every folder whose
# CMakeLists.txt declares a driver without HOST_ONLY, and every folder that declares none (what is
# not said to be host-only is held to the board's rules).
function(ftskill_board_capable_drivers root out)
  file(GLOB dirs LIST_DIRECTORIES true RELATIVE ${root}/drivers ${root}/drivers/*)
  set(board "")
  foreach(d ${dirs})
    if(NOT IS_DIRECTORY ${root}/drivers/${d})
      continue()
    endif()
    set(host_only FALSE)
    if(EXISTS ${root}/drivers/${d}/CMakeLists.txt)
      file(READ ${root}/drivers/${d}/CMakeLists.txt text)
      string(REGEX REPLACE "#[^\n]*" "" text "${text}")
      string(REGEX MATCHALL "ftskill_driver[ \t]*\\([^)]*\\)" calls "${text}")
      if(calls)
        set(host_only TRUE)
        foreach(call ${calls})
          if(NOT call MATCHES "[ \t\r\n(]HOST_ONLY[ \t\r\n)]")
            set(host_only FALSE)
          endif()
        endforeach()
      endif()
    endif()
    if(NOT host_only)
      list(APPEND board ${d})
    endif()
  endforeach()
  set(${out} ${board} PARENT_SCOPE)
endfunction()

function(ftskill_check_layering root_in)
  get_filename_component(root "${root_in}" ABSOLUTE)
  set(violations "")
  # Folder names of drivers and ports: a firmware include that starts with one names a driver.
  file(GLOB driver_dirs LIST_DIRECTORIES true RELATIVE ${root}/drivers ${root}/drivers/*)
  set(outer_dirs ${driver_dirs})
  file(GLOB port_dirs LIST_DIRECTORIES true RELATIVE ${root}/ports ${root}/ports/*)
  list(APPEND outer_dirs ${port_dirs})
  file(GLOB fw_dirs LIST_DIRECTORIES true RELATIVE ${root}/firmware ${root}/firmware/*)
  ftskill_board_capable_drivers(${root} board_drivers)
  foreach(layer platform firmware drivers)
    file(GLOB_RECURSE files ${root}/${layer}/*.hpp ${root}/${layer}/*.h ${root}/${layer}/*.cpp ${root}/${layer}/*.c)
    foreach(f ${files})
      set(board_driver FALSE)
      if(layer STREQUAL "drivers")
        file(RELATIVE_PATH in_drivers ${root}/drivers ${f})
        string(REGEX REPLACE "/.*" "" driver_dir "${in_drivers}")
        if(driver_dir IN_LIST board_drivers OR NOT in_drivers MATCHES "/")
          set(board_driver TRUE)
        endif()
      endif()
      file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include")
      foreach(line ${lines})
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" inc "${line}")
        # The first folder of the include ("slcan" of "slcan/slcan.hpp"), and whether it names one
        # of our platform, firmware or driver folders (then it is not a vendor or OS header).
        set(first "")
        if(inc MATCHES "^([^/]+)/")
          set(first ${CMAKE_MATCH_1})
        endif()
        set(ours FALSE)
        if(NOT first STREQUAL "" AND (first STREQUAL "platform" OR first IN_LIST driver_dirs OR first IN_LIST fw_dirs))
          set(ours TRUE)
        endif()
        set(bad "")
        if(inc MATCHES "\\.\\./")
          set(bad "relative include that leaves its folder")
        elseif(layer STREQUAL "platform" AND inc MATCHES "^(firmware|drivers|ports)/")
          set(bad "platform/ depends on nothing")
        elseif(layer STREQUAL "firmware" AND inc MATCHES "(^|/)(drivers|ports)/")
          set(bad "firmware/ cannot include drivers/ or ports/")
        elseif(layer STREQUAL "firmware" AND first IN_LIST outer_dirs AND NOT first IN_LIST fw_dirs)
          set(bad "firmware/ cannot include drivers/ or ports/")
        elseif(layer STREQUAL "firmware" AND NOT ours AND inc MATCHES "${FTSKILL_FORBIDDEN_HEADERS}")
          set(bad "firmware/ uses no vendor, OS or heap-using headers")
        elseif(layer STREQUAL "drivers" AND inc MATCHES "(^|/)ports/")
          set(bad "drivers/ cannot include ports/")
        elseif(board_driver AND NOT ours AND inc MATCHES "${FTSKILL_FORBIDDEN_HEADERS}")
          set(bad "a board-capable driver uses no vendor, OS or heap-using headers (a HOST_ONLY driver may)")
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
