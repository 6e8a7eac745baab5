# Every board.* test, for both board trees (cmake --preset stm32f405 | qemu), added from the
# top-level CMakeLists.txt after ports/ (tests/ itself is host only). The images, benchmarks and
# probes they run are defined where they are built (ports/stm32f405/CMakeLists.txt); these tests
# reach them by target name. Sections:
#   board.image.*    the image's own rules: no heap, size and stack within budget
#   board.layering.* the dependency rule on the board compiler
#   board.qemu.*     the QEMU images booted (netduinoplus2 only); three also need the host program
#   board.bench.*    instruction counts under QEMU -icount, with their goals (netduinoplus2 only)
set(image ftskill-${FTSKILL_TARGET})
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(FTSKILL_TARGET STREQUAL "netduinoplus2")
  find_program(QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
endif()

# --- board.image.* and board.layering.*: the build's own rules ------------------------------------
# The probes are built only by these tests (EXCLUDE_FROM_ALL), which must fail for the right reason.
add_test(NAME board.image.heap_symbols_fail_the_build
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=probe-heap
          "-DEXPECT=forbidden symbol.*malloc"
          -P ${PROJECT_SOURCE_DIR}/tests/build/expect_build_failure.cmake)
add_test(NAME board.layering.firmware_cannot_include_ports
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=probe-layering
          "-DEXPECT=board.hpp: No such file or directory"
          -P ${PROJECT_SOURCE_DIR}/tests/build/expect_build_failure.cmake)
add_test(NAME board.image.size_within_budget
  COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${image}> -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_image.cmake)

# Worst-case stack per task of each board image, from the compiler's call graph (-fcallgraph-info,
# cmake/stack_report.py); on the QEMU variant the test also boots the image and checks that the
# painted-stack high-water mark it measures is within the static bound. The lockstep image gets
# the static bound only (it needs a host to run).
add_test(NAME board.image.stack_per_task
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/stack_report.py
          -DBUILD=${CMAKE_BINARY_DIR} -DELF=$<TARGET_FILE:${image}> -DOBJDUMP=${CMAKE_OBJDUMP}
          -DSTACK_SIZE=${FTSKILL_STACK_SIZE} -DREPORT=${CMAKE_BINARY_DIR}/bin/${image}.stack.txt
          $<$<AND:$<STREQUAL:${FTSKILL_TARGET},netduinoplus2>,$<BOOL:${QEMU_SYSTEM_ARM}>>:-DQEMU=${QEMU_SYSTEM_ARM}>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/stack_test.cmake)
if(TARGET ${image}-lockstep)
  add_test(NAME board.image.stack_per_task_lockstep
    COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/stack_report.py
            -DBUILD=${CMAKE_BINARY_DIR} -DELF=$<TARGET_FILE:${image}-lockstep> -DOBJDUMP=${CMAKE_OBJDUMP}
            -DSTACK_SIZE=${FTSKILL_STACK_SIZE} -DREPORT=${CMAKE_BINARY_DIR}/bin/${image}-lockstep.stack.txt
            -P ${CMAKE_CURRENT_SOURCE_DIR}/stack_test.cmake)
endif()
# The analysis itself must refuse a stack overflow, recursion and dynamic frames (a fixture image).
add_test(NAME board.image.stack_analysis_bites
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DOBJDUMP=${CMAKE_OBJDUMP} -DPYTHON=${Python3_EXECUTABLE}
          -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/stack_report.py -DSOURCE=${PROJECT_SOURCE_DIR}/tests/build/stack_fixture.cpp
          -DWORK=${CMAKE_BINARY_DIR}/stack-fixture -P ${PROJECT_SOURCE_DIR}/tests/build/stack_analysis_test.cmake)

if(NOT FTSKILL_TARGET STREQUAL "netduinoplus2")
  return()
endif()

# --- board.qemu.*: the QEMU images booted -----------------------------------------------------------
add_test(NAME board.qemu.contract_violation_stops_motion
  COMMAND ${CMAKE_COMMAND} -DQEMU=${QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:${image}-contract-test>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/contract-test
          -P ${CMAKE_CURRENT_SOURCE_DIR}/qemu_safe_state_test.cmake)
# The lockstep image driven by a host script over a unix socket (lockstep_smoke.py): 2000 ticks
# with zero gauge samples, two robot heartbeats, X; frame periods and the report. The link socket
# goes to a temporary directory (a unix socket path has at most 107 characters).
add_test(NAME board.qemu.lockstep_runs_ticks_and_ends
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_smoke.py
          --qemu ${QEMU_SYSTEM_ARM} --elf $<TARGET_FILE:${image}-lockstep> --ticks 2000)
set_tests_properties(board.qemu.lockstep_runs_ticks_and_ends PROPERTIES TIMEOUT 300)
add_test(NAME board.qemu.boots_runs_scheduler_and_reports
  COMMAND ${CMAKE_COMMAND} -DQEMU=${QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:${image}>
          -DTICKS=${FTSKILL_QEMU_RUN_TICKS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/qemu_boot_test.cmake)

# Board tests that need the host program as well as the lockstep image, with the `ftskill` of the
# host preset's build: ./test-all.sh builds host before qemu, so build/host/bin/ftskill is there
# when these run. Labelled slow (QEMU's USART takes one byte at a time); `ctest -LE slow` leaves
# them out.
set(FTSKILL_HOST_PROGRAM "${PROJECT_SOURCE_DIR}/build/host/bin/ftskill" CACHE FILEPATH
    "The host build's ftskill program that drives the QEMU lockstep image (build the host preset first)")
set(lockstep_image ${image}-lockstep)
set(work ${CMAKE_CURRENT_BINARY_DIR})

# Replay equivalence: sim-recorded session into QEMU and into the host build, frames byte for byte.
add_test(NAME board.qemu.replay_equivalence
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=${FTSKILL_HOST_PROGRAM} -DIMAGE=$<TARGET_FILE:${lockstep_image}>
          -DWORK=${work}/replay -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_equivalence.cmake)
set_tests_properties(board.qemu.replay_equivalence PROPERTIES TIMEOUT 900 LABELS slow)  # about 5 min (QEMU link speed)

# Closed loop: the simulated cell against the QEMU image; the first Table II insertion completes.
add_test(NAME board.qemu.sim_target_qemu_completes_a_table_two_insertion
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=${FTSKILL_HOST_PROGRAM} -DIMAGE=$<TARGET_FILE:${lockstep_image}>
          -DWORK=${work}/closed_loop -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_target_qemu.cmake)
set_tests_properties(board.qemu.sim_target_qemu_completes_a_table_two_insertion PROPERTIES TIMEOUT 900 LABELS slow)  # about 6 min

# A KB over CAN (--kb FILE --target qemu): the harness pushes the KB with the image transfer while
# the image tares, the image takes it (its first FT_STATUS after the commit counts the 2 entries),
# and one centred insertion completes. One insertion, no acquisition: about a minute.
add_test(NAME board.qemu.sim_target_qemu_takes_a_kb_over_can
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=${FTSKILL_HOST_PROGRAM} -DTARGET=qemu:$<TARGET_FILE:${lockstep_image}>
          -DKB=${CMAKE_CURRENT_SOURCE_DIR}/two_entry_kb.json -DENTRIES=2 -DWORK=${work}/flashed_kb
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_flashed_kb.cmake)
set_tests_properties(board.qemu.sim_target_qemu_takes_a_kb_over_can PROPERTIES TIMEOUT 300 LABELS slow)

# --- board.bench.*: instruction counts under QEMU -icount -----------------------------------------
# One test per benchmark image bench-NAME.elf (ports/stm32f405/bench/NAME.cpp, listed in the
# global property FTSKILL_BOARD_BENCHES). Counts are exact under -icount, so each goal of
# docs/performance.md is the test's pass or fail criterion, set below.
get_property(benches GLOBAL PROPERTY FTSKILL_BOARD_BENCHES)
foreach(bench ${benches})
  add_test(NAME board.bench.${bench}
    COMMAND ${CMAKE_COMMAND} -DQEMU=${QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:bench-${bench}>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qemu_bench.cmake)
endforeach()
# The loop of known length measures the counting itself.
set_tests_properties(board.bench.calibration PROPERTIES
  PASS_REGULAR_EXPRESSION "bench calibration.six_instruction_loop instructions_per_op=6\\.0 ")
# The packed overlap equals the scalar one (selfcheck), and prediction < 20,000 instructions at
# 256 categories.
set_tests_properties(board.bench.artmap PROPERTIES
  PASS_REGULAR_EXPRESSION "bench artmap\\.selfcheck mismatches=0 .*bench artmap\\.predict\\.categories_256 instructions_per_op=(1[0-9][0-9][0-9][0-9]|[0-9]?[0-9]?[0-9]?[0-9])\\.[0-9] ")
# Every frame decoded (selfcheck); fails on a codec figure at or over 400 instructions, or an
# SLCAN figure at or over 600 ("## CAN protocol").
set_tests_properties(board.bench.can_codec PROPERTIES
  PASS_REGULAR_EXPRESSION "bench can.selfcheck failures=0"
  FAIL_REGULAR_EXPRESSION "bench can\\.[a-z_.]+ instructions_per_op=([4-9][0-9][0-9]|[0-9][0-9][0-9][0-9]+)\\.;bench slcan\\.[a-z_.0-9]+ instructions_per_op=([6-9][0-9][0-9]|[0-9][0-9][0-9][0-9]+)\\.")
# The whole F/T pipeline under 2,000 instructions per sample.
set_tests_properties(board.bench.ft_pipeline PROPERTIES
  PASS_REGULAR_EXPRESSION "bench ft\\.pipeline_per_sample instructions_per_op=1?[0-9]?[0-9][0-9]\\.[0-9] ")
# Fails when any fuzzy classification figure reaches 1,000 instructions.
set_tests_properties(board.bench.fuzzy_classify PROPERTIES
  FAIL_REGULAR_EXPRESSION "bench fuzzy\\.classify\\.[a-z_]+ instructions_per_op=[0-9][0-9][0-9][0-9]")
# The board's search loop finds the scalar search's winner and distance (selfcheck), and one
# monitoring step (best match) at the seed's 22 x 15 x 6 takes under 5,000 instructions.
set_tests_properties(board.bench.som PROPERTIES
  PASS_REGULAR_EXPRESSION "bench som\\.selfcheck mismatches=0 .*bench som\\.best_match\\.22x15x6 instructions_per_op=[0-4]?[0-9]?[0-9]?[0-9]\\.[0-9] ")
# The board's scores are the host's bit for bit (selfcheck), and no evaluation figure (the worst
# case and all 75 rules firing included) reaches 3,000 instructions.
set_tests_properties(board.bench.quality PROPERTIES
  PASS_REGULAR_EXPRESSION "bench quality\\.selfcheck mismatches=0 .*bench quality\\.evaluate\\.all_75_rules_fire instructions_per_op="
  FAIL_REGULAR_EXPRESSION "bench quality\\.evaluate\\.[a-z_0-9]+ instructions_per_op=([3-9][0-9][0-9][0-9]|[0-9][0-9][0-9][0-9][0-9]+)\\.")
# One control period of a contact-formation skill (classifier + event trigger + supervisor) at the
# classifier's full 128 categories: mean and worst period under 10,000 instructions (docs/secf.md, "Cost").
set_tests_properties(board.bench.secf PROPERTIES
  PASS_REGULAR_EXPRESSION "bench secf\\.period\\.categories_128 instructions_per_op=[0-9]?[0-9]?[0-9]?[0-9]\\.[0-9] .*bench secf\\.period_worst\\.categories_128 instructions_per_op=[0-9]?[0-9]?[0-9]?[0-9]\\.[0-9] .*bench secf\\.selfcheck failures=0")
# RFC 4493's examples, a frame accepted, replayed and forged (selfcheck); the crypto memory: no
# allocation refused and none after boot; a verified frame under 5,000 instructions (one or two
# AES input blocks), a refusal before the MAC under 400 ("## Authentication").
set_tests_properties(board.bench.secoc PROPERTIES
  PASS_REGULAR_EXPRESSION "bench secoc\\.crypto_memory .* refused_full=0 after_boot=0.*bench secoc\\.selfcheck failures=0"
  FAIL_REGULAR_EXPRESSION "bench secoc\\.verify\\.[a-z_.0-9]+ instructions_per_op=([5-9][0-9][0-9][0-9]|[0-9][0-9][0-9][0-9][0-9]+)\\.;bench secoc\\.verify\\.(replayed|over_budget) instructions_per_op=([4-9][0-9][0-9]|[0-9][0-9][0-9][0-9]+)\\.")
