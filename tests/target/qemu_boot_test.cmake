# Boots the QEMU variant of the board image on netduinoplus2, lets it run its fixed number of
# SysTick ticks, and checks the task counters it prints on USART1 and its semihosting exit code.
# -icount shift=0: virtual time follows executed instructions (1 ns each), so task run times do
# not depend on the host's load or on QEMU translating code the first time it runs; budgets are
# then checked in instructions (0.2 ms = 200,000 instructions), not Cortex-M4 cycles.
# The whole firmware core runs: F/T acquisition on a quiet front end, the controller idle with
# the GVN-PKB pre-trained at boot (16 entries, 16 ARTMAP categories), CAN as SLCAN on USART2.
#   cmake -DQEMU=qemu-system-arm -DELF=image.elf -DTICKS=2000 -P qemu_boot_test.cmake
execute_process(
  COMMAND ${QEMU} -M netduinoplus2 -nographic -monitor none -serial stdio
          -icount shift=0 -semihosting-config enable=on,target=native -kernel ${ELF}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 60)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "QEMU exit status ${rc} (want 0)\n${err}")
endif()
if(NOT out MATCHES "ftskill [0-9.]+ board=netduinoplus2")
  message(FATAL_ERROR "no boot banner on USART1")
endif()
if(NOT out MATCHES "run complete ticks=${TICKS}")
  message(FATAL_ERROR "the run did not complete its ${TICKS} ticks")
endif()

# Each task must have been released TICKS*1000/period times (+1: all are due at start); the
# releases it did not run are counted as skipped, never lost.
foreach(spec "safety;1000" "ft;1000" "control;1000" "telemetry;10000" "status;100000" "heartbeat;100000"
             "persist;100000" "report;1000000")
  list(GET spec 0 name)
  list(GET spec 1 period)
  if(NOT out MATCHES "task ${name} runs=([0-9]+) overruns=([0-9]+) skipped=([0-9]+) worst_us=([0-9]+)")
    message(FATAL_ERROR "no counters for task ${name}")
  endif()
  set(runs ${CMAKE_MATCH_1})
  set(overruns ${CMAKE_MATCH_2})
  set(skipped ${CMAKE_MATCH_3})
  math(EXPR releases "${runs} + ${skipped}")
  math(EXPR expected "${TICKS} * 1000 / ${period}")
  math(EXPR expected_max "${expected} + 1")
  if(releases LESS expected OR releases GREATER expected_max)
    message(FATAL_ERROR "task ${name}: runs ${runs} + skipped ${skipped} = ${releases}, want ${expected}..${expected_max}")
  endif()
  if(runs EQUAL 0)
    message(FATAL_ERROR "task ${name} never ran")
  endif()
  if(NOT overruns EQUAL 0)
    message(FATAL_ERROR "task ${name}: ${overruns} overruns in an idle run")
  endif()
endforeach()
if(NOT out MATCHES "skill mode=idle zone=none fault=none ")
  message(FATAL_ERROR "the controller is not idle and fault-free after an idle run")
endif()
if(NOT out MATCHES "kb entries=16 kind=given artmap categories_a=16 ")
  message(FATAL_ERROR "the GVN-PKB was not loaded and pre-trained at boot")
endif()
if(NOT out MATCHES "ft samples=([0-9]+) valid=([0-9]+) faulted=0 tares=1")
  message(FATAL_ERROR "the F/T pipeline did not tare and run fault-free")
endif()
if(NOT out MATCHES "stack used=([0-9]+) of ([0-9]+)")
  message(FATAL_ERROR "no stack high-water mark")
endif()
if(CMAKE_MATCH_1 EQUAL 0 OR NOT CMAKE_MATCH_1 LESS CMAKE_MATCH_2)
  message(FATAL_ERROR "implausible stack use ${CMAKE_MATCH_1} of ${CMAKE_MATCH_2}")
endif()
message(STATUS "QEMU image booted, ran ${TICKS} ticks and reported its task counters")
