# Interop: python-can (Debian's, /usr/bin/python3), canmatrix, can-utils log2long and tshark with
# docs/ftskill.lua read what ftskill writes. The packages are in cmake/apt-packages.txt.
set(interop_checks python_can_log canmatrix_dbc log2long tshark python_can_slcan_echo python_can_slcan_board)
foreach(check ${interop_checks})
  add_test(NAME interop.can.${check}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/can_interop.py ${check}
            --ftskill $<TARGET_FILE:ftskill> --source ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/work_${check})
  set_tests_properties(interop.can.${check} PROPERTIES TIMEOUT 120 LABELS interop)
endforeach()
