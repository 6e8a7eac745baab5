cmake_minimum_required(VERSION 3.25)
project(ftskill VERSION 0.1.0 LANGUAGES C CXX ASM)

# One source tree, five builds (CMakePresets.json): host, host-asan, stm32f405, qemu, and fuzz
# (the host tree with clang's libFuzzer, built on demand: tests/fuzz).
set(FTSKILL_TARGET host CACHE STRING "host | stm32f405 | netduinoplus2 (QEMU variant of the board image)")
set_property(CACHE FTSKILL_TARGET PROPERTY STRINGS host stm32f405 netduinoplus2)
option(FTSKILL_SANITIZE "Build the host with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FTSKILL_FUZZ "Build the fuzz targets with clang's libFuzzer, ASan and UBSan (the fuzz preset)" OFF)

if(FTSKILL_TARGET STREQUAL "host")
  set(FTSKILL_HOST TRUE)
  set(FTSKILL_BOARD FALSE)
elseif(FTSKILL_TARGET MATCHES "^(stm32f405|netduinoplus2)$")
  set(FTSKILL_HOST FALSE)
  set(FTSKILL_BOARD TRUE)
  if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
    message(FATAL_ERROR "FTSKILL_TARGET=${FTSKILL_TARGET} needs the cross toolchain: use the preset")
  endif()
else()
  message(FATAL_ERROR "FTSKILL_TARGET must be host, stm32f405 or netduinoplus2, not '${FTSKILL_TARGET}'")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(cmake/ftskill.cmake)
include(cmake/check_layering.cmake)
ftskill_check_layering(${PROJECT_SOURCE_DIR})

# Warnings for all of our code; errors everywhere (the host preset promises warnings as errors).
add_library(ftskill_warnings INTERFACE)
target_compile_options(ftskill_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Werror>)

# The firmware rules (docs/architecture.md, "Firmware rules") for everything that can go on the
# board, checked on the host build too so a rule break fails early: no exceptions, no RTTI, Eigen
# fixed-size only.
find_path(EIGEN3_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH)
if(NOT EIGEN3_INCLUDE_DIR)
  message(FATAL_ERROR "Eigen 3 not found: install libeigen3-dev (cmake/install-deps.sh does)")
endif()
# ftskill_eigen: Eigen with its allocations refused (EIGEN_NO_MALLOC), for the modules that use it
# only (the EIGEN keyword of ftskill_firmware_module and ftskill_driver), public to their users
# since their headers may use Eigen fixed-size types.
add_library(ftskill_eigen INTERFACE)
# EIGEN_DONT_VECTORIZE: the board has no SIMD, and SSE reductions on the host would sum in another
# order; scalar code on both rounds the same operations in the same order (the board's replay
# equivalence with the host build: docs/experiments.md, "Against the board image").
target_compile_definitions(ftskill_eigen INTERFACE EIGEN_NO_MALLOC EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE)
target_include_directories(ftskill_eigen SYSTEM INTERFACE ${EIGEN3_INCLUDE_DIR})
# ftskill_firmware_rules: private to each board-capable module, so host-only code that links a
# module keeps its exceptions.
add_library(ftskill_firmware_rules INTERFACE)
target_link_libraries(ftskill_firmware_rules INTERFACE ftskill_warnings)
# -ffp-contract=off: no fused multiply-add, so the board and the host round every float operation
# the same way and send byte-identical frames (replay equivalence, docs/experiments.md).
target_compile_options(ftskill_firmware_rules INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -ffp-contract=off>)
if(FTSKILL_BOARD)
  target_compile_options(ftskill_firmware_rules INTERFACE -Wdouble-promotion)
  target_compile_definitions(ftskill_firmware_rules INTERFACE NDEBUG)
  target_compile_definitions(ftskill_eigen INTERFACE FTSKILL_BOARD=1)
endif()

if(FTSKILL_BOARD)
  # Per-function stack usage (.su) and the call graph with it (.ci) next to the objects: the stack
  # budget of each task is walked from them (cmake/stack_report.py, board.image.stack_per_task).
  add_compile_options(-fstack-usage -fcallgraph-info=su)
endif()

if(FTSKILL_FUZZ)
  # The fuzz preset: every library a fuzz target links gets libFuzzer's coverage hooks and the
  # sanitizers; the targets themselves link libFuzzer (tests/fuzz/CMakeLists.txt). vptr is left out
  # as in FTSKILL_SANITIZE (board-capable libraries have no RTTI).
  if(NOT FTSKILL_HOST OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR FTSKILL_SANITIZE)
    message(FATAL_ERROR "FTSKILL_FUZZ needs the host target, clang and FTSKILL_SANITIZE off: use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FTSKILL_SANITIZE)
  # vptr checks need RTTI, which board-capable libraries do not have (-fno-rtti): leave them out.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()

# mbedTLS (ftskill_mbedcrypto) after the compile options above, so the board's copy is built with
# the stack usage and call graph the stack analysis reads.
include(cmake/mbedtls.cmake)
add_subdirectory(platform)
add_subdirectory(firmware)
add_subdirectory(drivers)
add_subdirectory(ports)
if(FTSKILL_HOST)
  add_subdirectory(tests)
else()
  # Every board.* test (tests/target/CMakeLists.txt), after ports/ has defined the images.
  add_subdirectory(tests/target)
endif()
