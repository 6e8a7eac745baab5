# tests/interop/robot: the robot-side reference (tools/robot/ftskill_robot.py, python-can) against
# the host build. dbc_reader and cli need no bus; the others start tools/robot/slcan_bus.py (two
# SLCAN adapters on ptys, one bus), `ftskill run --clock realtime --can slcan:PTY --ft zero` on one
# pty and the script on the other, and assert on the script's JSON log and the board's report.
# Packages: python3-can, python3-serial, python3-canmatrix (cmake/apt-packages.txt). The bus checks
# run in real time: PROCESSORS 2 keeps ctest (jobs 2) from running another test beside them, so the
# robot's heartbeat is never starved past the board's 100 ms supervision.
set(robot_checks dbc_reader cli insertion stop_command motion_failed ack_timeout heartbeat_lost strategy_refused)
foreach(check ${robot_checks})
  add_test(NAME interop.robot.${check}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/robot_interop.py ${check}
            --ftskill $<TARGET_FILE:ftskill> --source ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/work_${check})
  set_tests_properties(interop.robot.${check} PROPERTIES TIMEOUT 60 LABELS interop)
  if(NOT check MATCHES "^(dbc_reader|cli)$")
    set_tests_properties(interop.robot.${check} PROPERTIES PROCESSORS 2)
  endif()
endforeach()
