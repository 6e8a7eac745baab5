# board.image.stack_analysis_bites: compiles tests/build/stack_fixture.cpp for the Cortex-M4 in four
# variants and runs cmake/stack_report.py on each: the plain one must pass with every task
# reported; a 12 KiB frame must exceed the stack (exit 1); recursion and a variable-length array
# must be refused as unbounded (exit 2).
#   cmake -DCXX=arm-none-eabi-g++ -DOBJDUMP=arm-none-eabi-objdump -DPYTHON=python3
#         -DSCRIPT=stack_report.py -DSOURCE=stack_fixture.cpp -DWORK=DIR -P stack_analysis_test.cmake
foreach(spec "OK;0;stack size=8192 worst=" "DEEP;1;stack size=8192 worst=" "RECURSION;2;recursion, no bound" "VLA;2;dynamic stack frame")
  list(GET spec 0 case)
  list(GET spec 1 want_rc)
  list(GET spec 2 want_out)
  set(dir ${WORK}/${case})
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  execute_process(
    COMMAND ${CXX} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -std=c++17
            -Wno-vla -fno-exceptions -fno-rtti -ffreestanding -nostdlib -fcallgraph-info=su
            -DSTACK_CASE_${case} -Wl,--entry=reset_handler -Wl,--gc-sections -o ${dir}/fixture.elf ${SOURCE}
    WORKING_DIRECTORY ${dir} RESULT_VARIABLE crc OUTPUT_VARIABLE cout ERROR_VARIABLE cerr)
  if(NOT crc EQUAL 0)
    message(FATAL_ERROR "fixture ${case} did not compile:\n${cout}${cerr}")
  endif()
  execute_process(
    COMMAND ${PYTHON} ${SCRIPT} --build ${dir} --elf ${dir}/fixture.elf --objdump ${OBJDUMP} --stack-size 8192
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("--- ${case}: exit ${rc}\n${out}${err}")
  if(NOT rc EQUAL want_rc)
    message(FATAL_ERROR "case ${case}: exit ${rc}, want ${want_rc}")
  endif()
  if(NOT "${out}" MATCHES "${want_out}")
    message(FATAL_ERROR "case ${case}: output does not say '${want_out}'")
  endif()
endforeach()
