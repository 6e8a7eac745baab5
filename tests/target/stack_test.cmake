# board.image.stack_per_task: the static worst-case stack of the image (cmake/stack_report.py: every
# task from its entry, the main loop, the interrupts, the fault path, the exception frame) must fit
# the stack; with -DQEMU (the netduinoplus2 variant) the image is also booted for its fixed run and
# the painted-stack high-water mark it prints must not exceed the static bound (a bound below a
# measurement would mean the analysis missed a path).
#   cmake -DPYTHON=python3 -DSCRIPT=stack_report.py -DBUILD=DIR -DELF=IMAGE.elf -DOBJDUMP=objdump
#         -DSTACK_SIZE=8192 -DREPORT=FILE [-DQEMU=qemu-system-arm] -P stack_test.cmake
execute_process(
  COMMAND ${PYTHON} ${SCRIPT} --build ${BUILD} --elf ${ELF} --objdump ${OBJDUMP} --stack-size ${STACK_SIZE} --report ${REPORT}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "stack analysis failed (exit ${rc}): the worst case does not fit ${STACK_SIZE} bytes or cannot be bounded")
endif()
foreach(task safety ft control telemetry status heartbeat persist report)
  if(NOT out MATCHES "stack task ${task} bytes=[0-9]+ ")
    message(FATAL_ERROR "no stack figure for task ${task}")
  endif()
endforeach()
if(NOT out MATCHES "stack size=[0-9]+ worst=([0-9]+) margin=")
  message(FATAL_ERROR "no worst-case figure")
endif()
set(worst ${CMAKE_MATCH_1})
if(DEFINED QEMU)
  execute_process(
    COMMAND ${QEMU} -M netduinoplus2 -nographic -monitor none -serial stdio
            -icount shift=0 -semihosting-config enable=on,target=native -kernel ${ELF}
    OUTPUT_VARIABLE run RESULT_VARIABLE qrc TIMEOUT 60)
  if(NOT qrc EQUAL 0 OR NOT run MATCHES "stack used=([0-9]+) of ([0-9]+)")
    message(FATAL_ERROR "the QEMU run gave no stack high-water mark (exit ${qrc})\n${run}")
  endif()
  set(used ${CMAKE_MATCH_1})
  message("measured high-water mark ${used} bytes, static worst case ${worst} bytes")
  if(used GREATER worst)
    message(FATAL_ERROR "measured stack ${used} B exceeds the static bound ${worst} B: the analysis misses a path")
  endif()
  file(APPEND ${REPORT} "stack measured_high_water=${used} (QEMU run of the image)\n")
endif()
