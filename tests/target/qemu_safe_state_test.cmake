# The one safe-state path on the board image (QEMU variant): a contract violation at 300 ms must
# put FT_STOP and FT_FAULT (code 10, contract violation) on the bus (SLCAN on USART2), record the
# fault, print it on USART1 and end the run with exit status 3 (the QEMU variant's reset).
#   cmake -DQEMU=qemu-system-arm -DELF=image.elf -DWORK=dir -P qemu_safe_state_test.cmake
file(MAKE_DIRECTORY ${WORK})
set(can_out ${WORK}/usart2.txt)
file(REMOVE ${can_out})
execute_process(
  COMMAND ${QEMU} -M netduinoplus2 -nographic -monitor none -serial stdio -serial file:${can_out}
          -icount shift=0 -semihosting-config enable=on,target=native -kernel ${ELF}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 120)
message("${out}")
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "QEMU exit status ${rc} (want 3: safe state)\n${err}")
endif()
if(NOT out MATCHES "FAULT kind=contract")
  message(FATAL_ERROR "no fault record printed on USART1")
endif()
file(READ ${can_out} can)
string(REPLACE "\r" "\n" can "${can}")
message("USART2 (SLCAN):\n${can}")
# FT_STOP is 0x090 + node 1, FT_FAULT 0x080 + node 1 (docs/can-protocol.md): both, stop first.
string(FIND "${can}" "t0918" stop_at REVERSE)
string(FIND "${can}" "t0818" fault_at REVERSE)
if(stop_at EQUAL -1 OR fault_at EQUAL -1)
  message(FATAL_ERROR "FT_STOP and FT_FAULT not both on the bus")
endif()
if(fault_at LESS stop_at)
  message(FATAL_ERROR "FT_FAULT went out before FT_STOP")
endif()
# FT_FAULT data: byte 3 is the fault code (10 = contract violation).
string(SUBSTRING "${can}" ${fault_at} 21 fault_line)
string(SUBSTRING "${fault_line}" 11 2 code)
if(NOT code STREQUAL "0A")
  message(FATAL_ERROR "FT_FAULT carries code ${code}, want 0A (contract violation): ${fault_line}")
endif()
# Nothing but the fault may follow the stop.
string(SUBSTRING "${can}" ${stop_at} -1 after_stop)
string(REGEX MATCHALL "t[0-9A-F][0-9A-F][0-9A-F]" ids_after "${after_stop}")
foreach(id ${ids_after})
  if(NOT id STREQUAL "t091" AND NOT id STREQUAL "t081")
    message(FATAL_ERROR "${id} sent after FT_STOP")
  endif()
endforeach()
message(STATUS "contract violation: FT_STOP + FT_FAULT on the bus, fault recorded, safe exit")
