# Board tests that need the host program as well as a board image (issue 9): run from the
# netduinoplus2 build tree (cmake --preset qemu), with the `ftskill` of the host preset's build.
# ./test-all.sh builds host before qemu, so build/host/bin/ftskill is there when these run.
# Added from the top-level CMakeLists.txt for FTSKILL_TARGET=netduinoplus2 (tests/ itself is host
# only). Both tests are labelled slow (5-6 minutes each: QEMU's USART takes one byte at a time);
# `ctest -LE slow` leaves them out.
if(NOT FTSKILL_TARGET STREQUAL "netduinoplus2")
  return()
endif()
set(FTSKILL_HOST_PROGRAM "${PROJECT_SOURCE_DIR}/build/host/bin/ftskill" CACHE FILEPATH
    "The host build's ftskill program that drives the QEMU lockstep image (build the host preset first)")
set(lockstep_image ftskill-netduinoplus2-lockstep)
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

# A flashed KB (issue: --kb FILE --target qemu): the KB goes over the link as F/f records before K,
# the image boots from it (its first FT_STATUS counts the 2 entries), and one centred insertion
# completes. One insertion, no acquisition: about a minute.
add_test(NAME board.qemu.sim_target_qemu_boots_from_a_flashed_kb
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=${FTSKILL_HOST_PROGRAM} -DTARGET=qemu:$<TARGET_FILE:${lockstep_image}>
          -DKB=${PROJECT_SOURCE_DIR}/tests/target/two_entry_kb.json -DENTRIES=2 -DWORK=${work}/flashed_kb
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_flashed_kb.cmake)
set_tests_properties(board.qemu.sim_target_qemu_boots_from_a_flashed_kb PROPERTIES TIMEOUT 300 LABELS slow)
