# The `ftskill capture` command-line contract. Input captures are generated at test time by
# tests/data/capture/gen_session.py (fixture capture_sessions) or are hand-made files there.
set(cap_data ${PROJECT_SOURCE_DIR}/tests/data/capture)
set(cap_out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(cap_gen ${cap_data}/gen_session.py)
set(py /usr/bin/python3)

add_test(NAME capture.fixture.sessions
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cap_out})
add_test(NAME capture.fixture.clean
  COMMAND ${py} ${cap_gen} --insertions 2 --seed 3 --out ${cap_out}/clean.log --truth ${cap_out}/clean.truth.json)
add_test(NAME capture.fixture.faulty
  COMMAND ${py} ${cap_gen} --insertions 3 --seed 4 --fail-every 3
          --inject crc,gap,repeat,hbgap,errorframe,badlen,unknown,retry --out ${cap_out}/faulty.log
          --truth ${cap_out}/faulty.truth.json)
add_test(NAME capture.fixture.pcaps
  COMMAND ${CMAKE_COMMAND} -E env ${py} ${PROJECT_SOURCE_DIR}/tests/interop/capture/log_to_pcap.py
          ${cap_out}/clean.log ${cap_out}/clean_truncated.pcap --truncate 5)
add_test(NAME capture.fixture.bus
  COMMAND ${py} ${PROJECT_SOURCE_DIR}/tests/interop/capture/bus_frames.py ${cap_out}/clean.log ${cap_out}/bus_mixed.log
          --per-message 20)
add_test(NAME capture.fixture.screen
  COMMAND ${py} ${PROJECT_SOURCE_DIR}/tests/interop/capture/candump_screen.py ${cap_out}/clean.log
          ${cap_out}/clean_screen.txt --time a -x)
set_tests_properties(capture.fixture.sessions PROPERTIES FIXTURES_SETUP capture_dir)
set_tests_properties(capture.fixture.clean capture.fixture.faulty PROPERTIES FIXTURES_REQUIRED capture_dir
  FIXTURES_SETUP capture_sessions)
set_tests_properties(capture.fixture.pcaps capture.fixture.bus capture.fixture.screen PROPERTIES
  FIXTURES_REQUIRED capture_sessions FIXTURES_SETUP capture_pcaps)

function(capture_cli_test name)
  cmake_parse_arguments(C "" "RC;OUT;NOT_OUT;INPUT;FILE_MATCH" "ARGS;FILES;PNGS" ${ARGN})
  set(extra "")
  foreach(v OUT NOT_OUT INPUT FILE_MATCH)
    if(DEFINED C_${v})
      set(key ${v})
      if(v STREQUAL "OUT")
        set(key EXPECT_OUT)
      endif()
      list(APPEND extra "-D${key}=${C_${v}}")
    endif()
  endforeach()
  if(C_FILES)
    string(REPLACE ";" "|" files "${C_FILES}")
    list(APPEND extra "-DEXPECT_FILES=${files}")
  endif()
  if(C_PNGS)
    string(REPLACE ";" "|" pngs "${C_PNGS}")
    list(APPEND extra "-DPNG_FILES=${pngs}")
  endif()
  string(REPLACE ";" "|" args "$<TARGET_FILE:ftskill>;capture;${C_ARGS}")
  add_test(NAME cli.capture.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${args}" -DEXPECT_RC=${C_RC} ${extra}
            -P ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
  set_tests_properties(cli.capture.${name} PROPERTIES FIXTURES_REQUIRED "capture_sessions;capture_pcaps")
endfunction()

capture_cli_test(help_names_every_option RC 0 ARGS --help
  OUT "--json.*--csv.*--plots.*--heartbeat-timeout")
capture_cli_test(needs_a_file RC nonzero ARGS OUT "files is required")
capture_cli_test(clean_session_exits_0_with_its_table RC 0 ARGS ${cap_out}/clean.log
  OUT "insertions: 2.*complete.*complete" NOT_OUT "errors: [1-9]")
capture_cli_test(bus_errors_and_a_failed_insertion_exit_1 RC 1 ARGS ${cap_out}/faulty.log
  OUT "e2e_crc.*overload \\(force overload\\)")
capture_cli_test(reads_stdin_for_dash RC 0 INPUT ${cap_out}/clean.log ARGS -
  OUT "<stdin> +candump")
capture_cli_test(malformed_lines_are_named_and_the_rest_is_read RC 3 ARGS ${cap_data}/broken.log
  OUT "broken.log:3: malformed: column 32: expected a hex digit.*broken.log:6: time_backwards.*insertions: 1")
capture_cli_test(truncated_pcap_says_where_it_ends RC 3 ARGS ${cap_out}/clean_truncated.pcap
  OUT "file ends inside record [0-9]+ .* at byte [0-9]+")
capture_cli_test(missing_file_is_named_and_the_others_read RC 4 ARGS /nonexistent/bus.log ${cap_out}/clean.log
  OUT "cannot open /nonexistent/bus.log.*insertions: 2")
capture_cli_test(bad_dbc_names_line_and_column RC 3 ARGS --dbc ${cap_data}/bad.dbc ${cap_out}/clean.log
  OUT "--dbc: .*bad.dbc:4:[0-9]+: ")
capture_cli_test(bad_node_names_the_option RC nonzero ARGS --node 16 ${cap_out}/clean.log OUT "--node")
capture_cli_test(json_has_frames_by_name_errors_insertions RC 1
  ARGS ${cap_out}/faulty.log --quiet --json ${cap_out}/faulty.json
  FILES ${cap_out}/faulty.json
  FILE_MATCH "\"by_name\": {.*\"FT_MOTION\": {.*\"errors\": {.*\"frames\": {.*\"insertions\": \\[")
capture_cli_test(json_unwritable_path_fails RC 4 ARGS ${cap_out}/clean.log --quiet --json /nonexistent/dir/x.json
  OUT "cannot write /nonexistent/dir/x.json")
capture_cli_test(csv_writes_one_file_per_signal_group RC 0
  ARGS ${cap_out}/clean.log --quiet --csv ${cap_out}/csv
  FILES ${cap_out}/csv/FT_WRENCH_FORCE.csv ${cap_out}/csv/FT_MOTION.csv ${cap_out}/csv/FT_STATUS.csv
        ${cap_out}/csv/wrench_totals.csv ${cap_out}/csv/insertions.csv
  FILE_MATCH "^time_s,file,record,Fx,Fy,Fz,Sample\n1700000000\\.[0-9]+,0,[0-9]+,")
capture_cli_test(plots_renders_four_pngs RC 1
  ARGS ${cap_out}/faulty.log --quiet --plots ${cap_out}/plots
  PNGS ${cap_out}/plots/force_torque.png ${cap_out}/plots/merit.png ${cap_out}/plots/motions.png
       ${cap_out}/plots/xy_path.png)
capture_cli_test(progress_line_on_stderr RC 0 ARGS ${cap_out}/clean.log --quiet --progress
  OUT "capture: [0-9.]+ MB \\(100%\\), [0-9.]+ M frames, [0-9.]+ s, [0-9.]+ M frames/s")
capture_cli_test(merges_files_in_time_order RC 0 ARGS ${cap_out}/clean.log ${cap_data}/foreign_device.log
  OUT "2 file\\(s\\).*foreign_device.log +candump +3 frames")

set(bus_dbc ${cap_data}/bus)
capture_cli_test(bus_dbc_decodes_other_nodes_and_names_clashes RC 0
  ARGS ${cap_out}/bus_mixed.log --bus-dbc ${bus_dbc}/vehicle.dbc --bus-dbc ${bus_dbc}/uds_mux.dbc
  OUT "insertions: 2.*bus: [0-9]+ frames of other nodes decoded with 2 DBC file\\(s\\).*WHEEL_SPEEDS +0x1D0 +vehicle.dbc +21 .*UDS_RESPONSE.*clash: 0x1D0 IO_LEGACY_STATUS in .*uds_mux.dbc is WHEEL_SPEEDS of .*vehicle.dbc, which wins.*--bus-dbc: .*uds_mux.dbc defines id 0x1D0 \\(IO_LEGACY_STATUS\\), already WHEEL_SPEEDS")
capture_cli_test(bus_dbc_csv_adds_one_file_per_message RC 0
  ARGS ${cap_out}/bus_mixed.log --quiet --bus-dbc ${bus_dbc}/j1939.dbc --csv ${cap_out}/bus_csv
  FILES ${cap_out}/bus_csv/EEC1.csv ${cap_out}/bus_csv/FT_STATUS.csv ${cap_out}/bus_csv/insertions.csv
  FILE_MATCH "^time_s,file,record,EngTorqueMode,DriversDemandEngTorque,ActualEngTorque,EngSpeed,")
capture_cli_test(bus_dbc_json_lists_messages_signals_and_dbc_files RC 0
  ARGS ${cap_out}/bus_mixed.log --quiet --bus-dbc ${bus_dbc}/drive_float.dbc --json ${cap_out}/bus.json
  FILES ${cap_out}/bus.json
  FILE_MATCH "\"bus\": {.*\"clashes\": \\[.*\"Axis5_Heartbeat\".*\"Axis5_Get_Iq\": {.*\"Iq_Measured\": {.*\"dbc\": {.*\"role\": \"bus\"")
capture_cli_test(bus_dbc_defects_are_warned_with_line_and_the_rest_read RC 3
  ARGS ${cap_out}/clean.log --bus-dbc ${bus_dbc}/defects.dbc
  OUT "insertions: 2.*--bus-dbc: .*defects.dbc:9:[0-9]+: expected '\\)'.*--bus-dbc: .*defects.dbc:12:63: missing ';' ending CM_.*2 defect\\(s\\) in the DBC files")
capture_cli_test(reads_candump_screen_format RC 0 ARGS ${cap_out}/clean_screen.txt
  OUT "clean_screen.txt +candump-screen.*screen format, absolute times.*insertions: 2.*complete.*complete")
capture_cli_test(bad_socketcan_id_order_names_the_option RC nonzero ARGS ${cap_out}/clean.log --socketcan-id-order little
  OUT "--socketcan-id-order")

# The JSON matches what the generator put in the capture (an oracle written independently).
add_test(NAME cli.capture.json_matches_the_generated_truth
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DLOG=${cap_out}/faulty.log
          -DTRUTH=${cap_out}/faulty.truth.json -DOUT=${cap_out}/faulty.truth_check.json
          -DCOMPARE=${PROJECT_SOURCE_DIR}/tests/interop/capture/compare_truth.py
          -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_with_truth.cmake)
set_tests_properties(cli.capture.json_matches_the_generated_truth PROPERTIES FIXTURES_REQUIRED capture_sessions)
