# Worst-case stack per task of each board image, from the compiler's call graph (-fcallgraph-info,
# cmake/stack_report.py), as a test; on the QEMU variant the test also boots the image and checks
# that the painted-stack high-water mark it measures is within the static bound.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(QEMU_SYSTEM_ARM qemu-system-arm)
# The image of this preset (booted on QEMU for the high-water mark when it is the netduinoplus2
# smoke image) and, on netduinoplus2, the lockstep image (static bound only: it needs a host).
add_test(NAME board.image.stack_per_task
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/stack_report.py
          -DBUILD=${CMAKE_BINARY_DIR} -DELF=$<TARGET_FILE:ftskill-${FTSKILL_TARGET}> -DOBJDUMP=${CMAKE_OBJDUMP}
          -DSTACK_SIZE=${FTSKILL_STACK_SIZE} -DREPORT=${CMAKE_BINARY_DIR}/bin/ftskill-${FTSKILL_TARGET}.stack.txt
          $<$<AND:$<STREQUAL:${FTSKILL_TARGET},netduinoplus2>,$<BOOL:${QEMU_SYSTEM_ARM}>>:-DQEMU=${QEMU_SYSTEM_ARM}>
          -P ${PROJECT_SOURCE_DIR}/tests/target/stack_test.cmake)
if(TARGET ftskill-netduinoplus2-lockstep)
  add_test(NAME board.image.stack_per_task_lockstep
    COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/stack_report.py
            -DBUILD=${CMAKE_BINARY_DIR} -DELF=$<TARGET_FILE:ftskill-netduinoplus2-lockstep> -DOBJDUMP=${CMAKE_OBJDUMP}
            -DSTACK_SIZE=${FTSKILL_STACK_SIZE} -DREPORT=${CMAKE_BINARY_DIR}/bin/ftskill-netduinoplus2-lockstep.stack.txt
            -P ${PROJECT_SOURCE_DIR}/tests/target/stack_test.cmake)
endif()

# The analysis itself must refuse a stack overflow, recursion and dynamic frames (a fixture image).
add_test(NAME board.image.stack_analysis_bites
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DOBJDUMP=${CMAKE_OBJDUMP} -DPYTHON=${Python3_EXECUTABLE}
          -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/stack_report.py -DSOURCE=${PROJECT_SOURCE_DIR}/tests/build/stack_fixture.cpp
          -DWORK=${CMAKE_BINARY_DIR}/stack-fixture -P ${PROJECT_SOURCE_DIR}/tests/build/stack_analysis_test.cmake)
