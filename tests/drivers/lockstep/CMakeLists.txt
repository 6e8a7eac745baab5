ftskill_add_cpputest(test_lockstep SOURCES lockstep_test.cpp LINK drv_lockstep drv_slcan)
# The host end (ports/linux/sim/lockstep_host): flash transfers against the board's link.
ftskill_add_cpputest(test_lockstep_host SOURCES lockstep_host_test.cpp LINK ftskill_sim_experiment drv_lockstep)

# End to end on the host build's lockstep board (`ftskill sim --target host`, the QEMU image's
# composition in process): a KB file pushed over CAN with the image transfer is what the board takes
# while it tares, and a centred insertion completes with it. The QEMU image's twin is in tests/target.
add_test(NAME cli.sim.target_host_takes_a_kb_over_can
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DTARGET=host -DKB=${PROJECT_SOURCE_DIR}/tests/target/two_entry_kb.json
          -DENTRIES=2 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/flashed_kb -P ${PROJECT_SOURCE_DIR}/tests/target/sim_flashed_kb.cmake)
