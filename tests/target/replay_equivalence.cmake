# Replay equivalence: a session recorded from the host simulation is played into the QEMU lockstep
# image and into the host build; the CAN frames each sends must be identical, frame for frame and
# byte for byte, and the same as the frames the simulation's own board sent. The session holds the
# ACQ-PKB acquisition, on-line learning (the third Table II offset, (-0.7, -0.5, 0.8°), learning on:
# one pattern learned) and a force-limit stop (a collision run), and the test checks that it does,
# from the frames themselves (FT_STATUS mode, FT_PROGRESS patterns learned, FT_STOP reason bytes).
# About 42 s of board time, 42,000 ticks: about 2 minutes through QEMU, whose one-byte USART sets
# the pace (docs/experiments.md, "Against the board image").
#   cmake -DFTSKILL=build/host/bin/ftskill -DIMAGE=ftskill-netduinoplus2-lockstep.elf -DWORK=DIR
#         -P replay_equivalence.cmake
foreach(v FTSKILL IMAGE WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "replay_equivalence.cmake: -D${v}= is required")
  endif()
endforeach()
if(NOT EXISTS "${FTSKILL}")
  message(FATAL_ERROR "no host program at ${FTSKILL}: build the host preset first (cmake --preset host && "
                      "cmake --build --preset host), or set FTSKILL_HOST_PROGRAM in this build tree")
endif()
if(NOT EXISTS "${IMAGE}")
  message(FATAL_ERROR "no lockstep image at ${IMAGE}")
endif()
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/offsets.csv "dx_mm,dy_mm,drz_deg\n-0.7,-0.5,0.8\n")

function(run what)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  message("${what}:\n${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: exit status ${rc}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

string(TIMESTAMP t0 "%s")
run("record (ftskill sim --record)" ${FTSKILL} sim --kb acq --learning on --offsets ${WORK}/offsets.csv
    --collision 2 --record ${WORK}/session.txt --quiet)
set(sim_out "${out}")
run("replay into the host build" ${FTSKILL} replay-session ${WORK}/session.txt --target host --frames ${WORK}/host.frames)
set(host_out "${out}")
run("replay into QEMU" ${FTSKILL} replay-session ${WORK}/session.txt --target qemu:${IMAGE} --frames ${WORK}/qemu.frames
    --console ${WORK}/qemu-console.txt)
set(qemu_out "${out}")
run("the simulation's own frames" ${FTSKILL} replay-session ${WORK}/session.txt --target recorded
    --frames ${WORK}/recorded.frames)
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
message("replay_equivalence: ${seconds} s")

# What the session must contain, read from the frames the host build sent.
if(NOT host_out MATCHES "acquisition yes \\(PKB entries ([0-9]+)\\)" OR CMAKE_MATCH_1 EQUAL 0)
  message(FATAL_ERROR "the session has no ACQ-PKB acquisition (FT_STATUS never reported acquiring, or no PKB entries)")
endif()
if(NOT host_out MATCHES "patterns learned ([0-9]+)" OR CMAKE_MATCH_1 EQUAL 0)
  message(FATAL_ERROR "the session has no on-line learning (FT_PROGRESS patterns learned is 0)")
endif()
if(NOT host_out MATCHES "stops:[^\n]* overload=[1-9]")
  message(FATAL_ERROR "the session has no force-limit stop (no FT_STOP with reason 5, overload)")
endif()
if(NOT host_out MATCHES "stops:[^\n]* insertion_complete=1")
  message(FATAL_ERROR "the insertion did not complete (FT_STOP reason 1)")
endif()

# Frame for frame, byte for byte.
function(same a b)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/${a}.frames ${WORK}/${b}.frames RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    execute_process(COMMAND diff ${WORK}/${a}.frames ${WORK}/${b}.frames OUTPUT_VARIABLE d)
    string(SUBSTRING "${d}" 0 2000 d)
    message(FATAL_ERROR "${a} and ${b} sent different frames (${WORK}/${a}.frames, ${WORK}/${b}.frames):\n${d}")
  endif()
endfunction()
file(SIZE ${WORK}/host.frames host_bytes)
if(host_bytes EQUAL 0)
  message(FATAL_ERROR "the host build sent no frames")
endif()
same(host qemu)
same(host recorded)
message("replay_equivalence: host build, QEMU image and the simulation sent the same frames (${host_bytes} bytes)")
