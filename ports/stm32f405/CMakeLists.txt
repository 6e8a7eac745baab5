# The board image (FTSKILL_TARGET=stm32f405) or its QEMU variant (netduinoplus2).
# Budgets of the board image (docs/performance.md, "Memory budgets of the board image": flash under 128 KiB, static RAM under 64 KiB with
# 256 ARTa categories); the link fails beyond them (linker/stm32f4-sections.ld, check_image.cmake).
set(FTSKILL_FLASH_BUDGET 131072 CACHE STRING "Flash budget of the board image in bytes")
set(FTSKILL_RAM_BUDGET 65536 CACHE STRING "Static RAM budget (data + bss + stack in SRAM) in bytes")
set(FTSKILL_STACK_SIZE 8192 CACHE STRING "Main stack size in bytes")
# The QEMU lockstep image holds its knowledge-base flash in RAM (64 KiB): a budget of its own, within
# the 128 KiB of SRAM QEMU gives the netduinoplus2 (the board image's budget is unchanged).
set(FTSKILL_LOCKSTEP_RAM_BUDGET 122880 CACHE STRING "Static RAM budget of the QEMU lockstep image in bytes")
set(FTSKILL_QEMU_RUN_TICKS 2000 CACHE STRING "Ticks the QEMU smoke image runs before it reports and exits")

if(FTSKILL_TARGET STREQUAL "netduinoplus2")
  set(image ftskill-netduinoplus2)
  set(linker_script ${PROJECT_SOURCE_DIR}/linker/netduinoplus2.ld)
  set(board_defs FTSKILL_QEMU=1 FTSKILL_RUN_TICKS=${FTSKILL_QEMU_RUN_TICKS} FTSKILL_BOARD_NAME="netduinoplus2")
else()
  set(image ftskill-stm32f405)
  set(linker_script ${PROJECT_SOURCE_DIR}/linker/stm32f405.ld)
  set(board_defs FTSKILL_QEMU=0 FTSKILL_BOARD_NAME="stm32f405")
endif()

# Port sources shared by the image and the probes below.
add_library(port_stm32f405 STATIC board.cpp startup.cpp)
target_link_libraries(port_stm32f405 PUBLIC fw_core drv_stm32f405_map PRIVATE ftskill_firmware_rules)
target_compile_definitions(port_stm32f405 PUBLIC ${board_defs})

# ftskill_board_image(NAME SOURCES ... LINK ... [RAM_BUDGET bytes] [EXCLUDE_FROM_ALL])
# RAM_BUDGET overrides FTSKILL_RAM_BUDGET for this image only (a test image with extra RAM).
function(ftskill_board_image name)
  cmake_parse_arguments(I "EXCLUDE_FROM_ALL" "RAM_BUDGET" "SOURCES;LINK" ${ARGN})
  if(NOT I_RAM_BUDGET)
    set(I_RAM_BUDGET ${FTSKILL_RAM_BUDGET})
  endif()
  if(I_EXCLUDE_FROM_ALL)
    add_executable(${name} EXCLUDE_FROM_ALL ${I_SOURCES})
  else()
    add_executable(${name} ${I_SOURCES})
  endif()
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${linker_script};${PROJECT_SOURCE_DIR}/linker/stm32f4-sections.ld")
  target_compile_definitions(${name} PRIVATE FTSKILL_VERSION="${PROJECT_VERSION}")
  target_link_libraries(${name} PRIVATE ftskill_firmware_rules)
  # port_stm32f405 last, in a group: the libraries' references to contract_violation() resolve to it.
  target_link_libraries(${name} PRIVATE -Wl,--start-group ${I_LINK} port_stm32f405 -Wl,--end-group)
  target_link_options(${name} PRIVATE
    -T${linker_script} -L${PROJECT_SOURCE_DIR}/linker
    -Wl,-Map=${CMAKE_BINARY_DIR}/bin/${name}.map -Wl,--print-memory-usage
    -Wl,--defsym=FTSKILL_FLASH_BUDGET=${FTSKILL_FLASH_BUDGET}
    -Wl,--defsym=FTSKILL_RAM_BUDGET=${I_RAM_BUDGET}
    -Wl,--defsym=FTSKILL_STACK_SIZE=${FTSKILL_STACK_SIZE})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${name}> -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
            -DREPORT=${CMAKE_BINARY_DIR}/bin/${name}.size.txt
            -P ${PROJECT_SOURCE_DIR}/cmake/check_image.cmake
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> ${CMAKE_BINARY_DIR}/bin/${name}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${name}> ${CMAKE_BINARY_DIR}/bin/${name}.hex
    VERBATIM)
endfunction()

# One root file per image: board_main.cpp (the board), qemu_smoke_main.cpp (the QEMU smoke image
# and its safe-state test twin), lockstep_main.cpp (the QEMU lockstep image); image.cpp is what
# every image prints.
if(FTSKILL_TARGET STREQUAL "netduinoplus2")
  set(smoke_link fw_app drv_slcan drv_stm32_usart2 drv_quiet_front_end drv_null_storage)
  ftskill_board_image(${image} SOURCES qemu_smoke_main.cpp image.cpp LINK ${smoke_link})
  # The same image with a contract violation at 300 ms: the safe-state test below.
  ftskill_board_image(${image}-contract-test SOURCES qemu_smoke_main.cpp image.cpp LINK ${smoke_link})
  target_compile_definitions(${image}-contract-test PRIVATE FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS=300)
  # The lockstep image: the whole controller driven by a host over USART2 (ports/lockstep_board,
  # docs/board.md "The lockstep image"). Its 64 KiB RAM flash counts against the RAM budget of
  # this image only.
  ftskill_board_image(${image}-lockstep SOURCES lockstep_main.cpp image.cpp LINK port_lockstep_board drv_stm32_usart2
                      RAM_BUDGET ${FTSKILL_LOCKSTEP_RAM_BUDGET})
else()
  ftskill_board_image(${image} SOURCES board_main.cpp image.cpp
                      LINK fw_app drv_bxcan drv_ads131m06 drv_stm32_flash drv_stm32_spi1)
endif()

# Probes for the build's own rules: built only by their tests (tests/target/CMakeLists.txt declares
# every board.* test).
ftskill_board_image(probe-heap EXCLUDE_FROM_ALL SOURCES probes/heap_probe.cpp LINK fw_core)
add_library(probe-layering OBJECT EXCLUDE_FROM_ALL probes/layering_probe.cpp)
target_link_libraries(probe-layering PRIVATE fw_core)

# Instruction-count benchmarks (QEMU variant only): every bench/NAME.cpp but bench_main.cpp is an
# image bench-NAME.elf; an optional bench/NAME.cmake sets BENCH_LINK (firmware modules it needs).
# Each NAME goes to the global FTSKILL_BOARD_BENCHES, the test board.bench.NAME (tests/target).
if(FTSKILL_TARGET STREQUAL "netduinoplus2")
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  list(FILTER bench_sources EXCLUDE REGEX "bench_main\\.cpp$")
  foreach(src ${bench_sources})
    get_filename_component(bench ${src} NAME_WE)
    set(BENCH_LINK "")
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/${bench}.cmake)
      include(${CMAKE_CURRENT_SOURCE_DIR}/bench/${bench}.cmake)
    endif()
    ftskill_board_image(bench-${bench} SOURCES ${src} bench/bench_main.cpp LINK ${BENCH_LINK} fw_core)
    set_property(GLOBAL APPEND PROPERTY FTSKILL_BOARD_BENCHES ${bench})
  endforeach()
endif()
