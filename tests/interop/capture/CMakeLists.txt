# tests/interop/capture: `ftskill capture` on captures written by python-can, can-utils
# (log2asc/asc2log), Wireshark (text2pcap, tshark) and by format writers in this folder
# (added from tests/ports/linux_capture, so they run with the host tests). Tools: python3-can,
# can-utils, tshark (cmake/apt-packages.txt).
foreach(case python_can_writer asc_round_trip text2pcap tshark_converted tshark_fields byte_orders broken_files own_writers
             candump_screen cooked_and_id_orders bus_dbc_canmatrix)
  add_test(NAME interop.capture.${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.py ${case} $<TARGET_FILE:ftskill>
            ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(interop.capture.${case} PROPERTIES TIMEOUT 120)
endforeach()
