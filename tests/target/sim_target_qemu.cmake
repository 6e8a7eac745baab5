# Closed loop (docs/experiments.md, "Against the board image"): `ftskill sim --target qemu:IMAGE`
# runs the simulated cell against the QEMU lockstep image: the ACQ-PKB acquisition, then the first
# Table II insertion (0.7 mm, 0.8 mm, 0.8 deg, learning on), which must complete; the program must
# say it ran over the lockstep link. The run's session (--record: what QEMU took in and sent)
# replayed into the host build must give QEMU's frames again, byte for byte. About 42 s of board
# time: some 5 minutes.
#   cmake -DFTSKILL=build/host/bin/ftskill -DIMAGE=ftskill-netduinoplus2-lockstep.elf -DWORK=DIR
#         -P sim_target_qemu.cmake
if(NOT EXISTS "${FTSKILL}")
  message(FATAL_ERROR "no host program at ${FTSKILL}: build the host preset first (cmake --preset host && "
                      "cmake --build --preset host), or set FTSKILL_HOST_PROGRAM in this build tree")
endif()
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/table_two_first.csv "dx_mm,dy_mm,drz_deg\n0.7,0.8,0.8\n")
execute_process(COMMAND ${FTSKILL} sim --target qemu:${IMAGE} --kb acq --offsets ${WORK}/table_two_first.csv --quiet
                        --json ${WORK}/sim.json --record ${WORK}/qemu.session
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ftskill sim --target qemu: exit status ${rc}")
endif()
if(NOT out MATCHES "ACQ-PKB: acquired" OR NOT out MATCHES "summary: success 1/1")
  message(FATAL_ERROR "the acquisition or the Table II insertion did not complete through QEMU")
endif()
if(NOT out MATCHES "board: qemu:[^\n]* over the lockstep link, [1-9][0-9]* ticks")
  message(FATAL_ERROR "the run did not go through the lockstep link")
endif()
foreach(target recorded host)
  execute_process(COMMAND ${FTSKILL} replay-session ${WORK}/qemu.session --target ${target} --frames ${WORK}/${target}.frames
                  OUTPUT_VARIABLE rout ERROR_VARIABLE rerr RESULT_VARIABLE rc)
  message("${rout}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "replay-session --target ${target}: exit status ${rc}\n${rerr}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/recorded.frames ${WORK}/host.frames RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  execute_process(COMMAND diff ${WORK}/recorded.frames ${WORK}/host.frames OUTPUT_VARIABLE d)
  string(SUBSTRING "${d}" 0 2000 d)
  message(FATAL_ERROR "the host build, replaying QEMU's closed-loop session, sent other frames than QEMU:\n${d}")
endif()
