# Runs a benchmark image under QEMU with exact instruction counting and prints its figures
# (cmake -P). -DQEMU=qemu-system-arm -DELF=bench-NAME.elf [-DOUTPUT=file to keep the lines]
execute_process(
  COMMAND ${QEMU} -M netduinoplus2 -nographic -monitor none -serial stdio -icount shift=0
          -semihosting-config enable=on,target=native -kernel ${ELF}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 600)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "QEMU exit status ${rc}\n${err}")
endif()
if(NOT out MATCHES "bench complete")
  message(FATAL_ERROR "benchmark did not complete")
endif()
if(OUTPUT)
  file(WRITE ${OUTPUT} "${out}")
endif()
