# Tests of the simulated cell (ports/linux/sim): scene validation, the replacement narrow phase,
# contact signs, the naive rule controller on the seed's offsets, the simulated F/T front end.
ftskill_add_cpputest(test_linux_sim
  SOURCES scene_test.cpp box_collision_test.cpp cylinder_collision_test.cpp hole_collision_test.cpp cell_test.cpp
          sensor_test.cpp robot_controller_test.cpp experiment_test.cpp
  LINK ftskill_sim ftskill_sim_experiment fw_ft fw_proto drv_can_sim ftskill_host)
# The host benchmark lives in tests/bench/sim (tests/CMakeLists.txt does not walk tests/bench).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/sim ${CMAKE_BINARY_DIR}/tests/bench/sim)

# `ftskill sim` command line (the contract): options, errors, JSON, deterministic captures.
set(sim_cli ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
set(sim_out ${CMAKE_CURRENT_BINARY_DIR})
file(WRITE ${sim_out}/centred.csv "dx_mm,dy_mm,drz_deg\n0,0,0\n")
file(WRITE ${sim_out}/bad_row.csv "0.7,0.8,0.8\n0.7,abc,0.8\n")
function(sim_cli_test name rc out)
  string(REPLACE ";" "|" args "$<TARGET_FILE:ftskill>;sim;${ARGN}")
  add_test(NAME cli.sim.${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${args}" -DEXPECT_RC=${rc} "-DEXPECT_OUT=${out}"
                                        -P ${sim_cli})
endfunction()
sim_cli_test(unknown_peg_names_the_option nonzero "--peg" --peg hexagon)
sim_cli_test(bad_chamfer_names_the_option nonzero "--chamfer" --chamfer wide)
sim_cli_test(bad_clearance_names_the_parameter nonzero "clearance_mm" --clearance -0.1)
sim_cli_test(bad_offsets_row_names_file_and_line nonzero "bad_row.csv:2: column 2" --offsets ${sim_out}/bad_row.csv)
sim_cli_test(offsets_and_monte_carlo_exclude_each_other nonzero "excludes" --offsets ${sim_out}/centred.csv --monte-carlo 3)
sim_cli_test(bad_max_offset_names_the_option nonzero "--max-offset" --monte-carlo 2 --max-offset 1,2)
sim_cli_test(unwritable_json_fails_before_running nonzero "cannot write /nonexistent/x.json"
  --offsets ${sim_out}/centred.csv --json /nonexistent/x.json)
sim_cli_test(centred_insertion_succeeds 0 "summary: success 1/1" --offsets ${sim_out}/centred.csv --quiet)
add_test(NAME cli.sim.json_has_the_contract_fields
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--offsets|${sim_out}/centred.csv|--quiet|--json|${sim_out}/centred.json"
          -DEXPECT_RC=0 -DEXPECT_FILE=${sim_out}/centred.json
          "-DFILE_MATCH=\"offset\": \\[[^]]*\\].*\"success\": true.*\"summary\".*\"mean_alignment_motions\".*\"success_rate\": 1.0.*\"total_new_patterns\""
          -P ${sim_cli})
# Per-axis normalisation: the default splits the moments (Mx, My 0.4 N m; Mz 0.04 N m); a third
# number is Mz's own full scale, two numbers give Mz the moments' full scale.
add_test(NAME cli.sim.default_full_scale_gives_mz_its_own
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--offsets|${sim_out}/centred.csv|--quiet|--json|${sim_out}/fs_default.json"
          -DEXPECT_RC=0 -DEXPECT_FILE=${sim_out}/fs_default.json
          "-DFILE_MATCH=\"full_scale\": {[^}]*\"mz_nm\": 0.04,[^}]*\"n\": 2.0,[^}]*\"nm\": 0.4"
          -P ${sim_cli})
add_test(NAME cli.sim.two_number_full_scale_gives_mz_the_moments_scale
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--offsets|${sim_out}/centred.csv|--quiet|--full-scale|2,0.2|--json|${sim_out}/fs_two.json"
          -DEXPECT_RC=0 -DEXPECT_FILE=${sim_out}/fs_two.json
          "-DFILE_MATCH=\"full_scale\": {[^}]*\"mz_nm\": 0.2,[^}]*\"nm\": 0.2"
          -P ${sim_cli})
sim_cli_test(full_scale_of_four_numbers_names_the_option nonzero "--full-scale" --full-scale 2,0.4,0.04,1)
sim_cli_test(negative_mz_full_scale_is_refused nonzero "--full-scale: must be >= 0" --full-scale 2,0.4,-0.04)
# --kb FILE: the board boots from a flashed KB (a provisioning image) instead of the GVN-PKB.
file(WRITE ${sim_out}/not_a_kb.txt "hello\n")
file(WRITE ${sim_out}/acq_run.json "{\"acquisition\": {\"chamfered\": false, \"entries\": [
  {\"pattern\": [0.5, 0.5, 1.0, 0.5, 0.5, 0.5], \"motion\": \"Z+\"},
  {\"pattern\": [0.5, 0.5, 0.5, 0.5, 0.5, 0.5], \"motion\": \"Z-\"}]}}\n")
file(WRITE ${sim_out}/bad_motion.json "{\"acquisition\": {\"entries\": [
  {\"pattern\": [0.5, 0.5, 1.0, 0.5, 0.5, 0.5], \"motion\": \"Z+\"},
  {\"pattern\": [0.5, 0.5, 0.5, 0.5, 0.5, 0.5], \"motion\": \"Q\"}]}}\n")
file(WRITE ${sim_out}/bad_value.json "{\"format\": \"ftskill-kb\", \"version\": 1, \"entries\": [
  {\"pattern\": [0.5, 0.5, 1.5, 0.5, 0.5, 0.5], \"motion\": \"Z+\"}]}\n")
sim_cli_test(kb_file_that_is_no_kb_exits_3 3 "not_a_kb.txt: neither a knowledge-base image" --kb ${sim_out}/not_a_kb.txt)
sim_cli_test(kb_file_missing_exits_3 3 "cannot read the file" --kb ${sim_out}/does_not_exist.kb)
sim_cli_test(kb_json_with_a_bad_motion_names_the_entry 3 "entries\\[1\\].motion: 'Q'" --kb ${sim_out}/bad_motion.json)
sim_cli_test(kb_json_with_a_value_above_one_names_it 3 "entries\\[0\\].pattern\\[2\\]: 1.500000 is outside" --kb ${sim_out}/bad_value.json)
add_test(NAME cli.sim.kb_image_with_a_bad_crc_exits_3
  COMMAND ${CMAKE_COMMAND} "-DBEFORE=$<TARGET_FILE:ftskill>|kb|import|${PROJECT_SOURCE_DIR}/docs/data/gvn-pkb.csv|-o|${sim_out}/corrupt.kb"
          -DCORRUPT=${sim_out}/corrupt.kb -DCORRUPT_OFFSET=30
          "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--kb|${sim_out}/corrupt.kb|--offsets|${sim_out}/centred.csv|--quiet"
          -DEXPECT_RC=3 "-DEXPECT_OUT=image refused: crc mismatch"
          -P ${sim_cli})
add_test(NAME cli.sim.kb_image_from_kb_import_is_flashed_and_booted
  COMMAND ${CMAKE_COMMAND} "-DBEFORE=$<TARGET_FILE:ftskill>|kb|import|${PROJECT_SOURCE_DIR}/docs/data/gvn-pkb.csv|-o|${sim_out}/gvn.kb"
          "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--kb|${sim_out}/gvn.kb|--offsets|${sim_out}/centred.csv|--quiet|--json|${sim_out}/kb_image.json"
          -DEXPECT_RC=0 "-DEXPECT_OUT=KB .*gvn.kb" -DEXPECT_FILE=${sim_out}/kb_image.json
          "-DFILE_MATCH=\"boot\": {[^}]*\"given_pkb\": false,[^}]*\"kb_entries\": 16,[^}]*\"pretrained_pairs\": 32,[^}]*\"provisioned\": true"
          -P ${sim_cli})
add_test(NAME cli.sim.kb_export_json_is_accepted
  COMMAND ${CMAKE_COMMAND} "-DBEFORE=$<TARGET_FILE:ftskill>|kb|export|--given|--format|json|-o|${sim_out}/gvn_export.json"
          "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--kb|${sim_out}/gvn_export.json|--offsets|${sim_out}/centred.csv|--quiet|--json|${sim_out}/kb_export.json"
          -DEXPECT_RC=0 -DEXPECT_FILE=${sim_out}/kb_export.json
          "-DFILE_MATCH=\"kb_entries\": 16,[^}]*\"provisioned\": true"
          -P ${sim_cli})
add_test(NAME cli.sim.acquisition_entries_of_a_sim_json_are_accepted
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:ftskill>|sim|--kb|${sim_out}/acq_run.json|--offsets|${sim_out}/centred.csv|--quiet|--json|${sim_out}/kb_acq_run.json"
          -DEXPECT_RC=0 -DEXPECT_FILE=${sim_out}/kb_acq_run.json
          "-DFILE_MATCH=\"kb_entries\": 2,[^}]*\"pretrained_pairs\": 4,[^}]*\"provisioned\": true"
          -P ${sim_cli})
add_test(NAME cli.sim.same_seed_gives_identical_candump_capture
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DOUT=${sim_out} -DFORMAT=log
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_determinism.cmake)
add_test(NAME cli.sim.same_seed_gives_identical_pcap_capture
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DOUT=${sim_out} -DFORMAT=pcap
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_determinism.cmake)
# Golden digests: short runs whose captures (and one --record session) must stay byte for byte what
# they were when the behaviour last changed on purpose (golden_digest.cmake says how to update them).
# A refactoring of the core, the link or the harness keeps every one.
function(sim_golden name rc digest)
  cmake_parse_arguments(G "" "RECORD;FORMAT" "ARGS" ${ARGN})
  string(REPLACE ";" "|" args "${G_ARGS}")
  set(extra "")
  if(G_RECORD)
    list(APPEND extra -DRECORD_DIGEST=${G_RECORD})
  endif()
  if(G_FORMAT)
    list(APPEND extra -DFORMAT=${G_FORMAT})
  endif()
  add_test(NAME cli.sim.golden_digest_${name}
    COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DOUT=${sim_out} -DNAME=${name} "-DARGS=${args}"
            -DEXPECT_RC=${rc} -DDIGEST=${digest} ${extra} -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_digest.cmake)
endfunction()
set(golden_offsets ${CMAKE_CURRENT_SOURCE_DIR}/golden_offsets.csv)
# seed 000 Tables I and II as docs/experiments.md runs them (16 insertions each, about 5 s each).
# Last changed on purpose by the robot's pose: the simulated robot sends the three ROBOT_POSE frames
# at 100 Hz and after every acknowledged motion (every run; without them the captures are the ones
# before, frame for frame); docs/experiments.md, "Golden digests".
sim_golden(table_one_acq 0 6d36178d74901f1e5773087e482b4cbc148ffec8e29067d73018c88f91cdf8e2 ARGS --kb acq --seed 1)
sim_golden(table_one_gvn 0 9335ad4f4b5560fede22a19728a84f9cdbfda5d5891f5b2ecc39ed2b90acad18 ARGS --kb gvn --seed 1)
# Short runs: the rim search and the press take-back, random offsets with learning, the pcap
# writer, and the lockstep link in process with its --record session (the same frames as built in).
sim_golden(chamferless 0 8eae0661fe6b0045faeadd5a46f1ab02a0c16392a5c7ad29b50f6dd3c51e5e7e
  ARGS --chamfer none --kb acq --seed 1 --offsets ${golden_offsets})
sim_golden(monte_carlo_learning 0 793aa95e6448b00c7cfb59014dcfcf8d229a890e88381cef63a418f47576258a
  ARGS --kb gvn --monte-carlo 3 --seed 7 --max-offset 1.5,1.5,1.5 --learning on)
sim_golden(gvn_pcap 0 96afe5fd4a73a97ad79ba9d14b5eb9a02b7fb123329741d5de399db934730b73 FORMAT pcap ARGS --kb gvn --seed 1 --offsets ${golden_offsets})
sim_golden(target_host 0 db26f9c3a5a90a0a13ac4546ea09f6b4a8f8be39df53b1af21911273543c5d4f
  RECORD 134293eaf9f68769fe4a3f2124d25987e2dca0c133f36c221c15ed3d0ccf3043
  ARGS --kb gvn --seed 1 --offsets ${golden_offsets} --target host)
# The contact-state monitor in the simulated cell (sim_monitor.cmake): a map of the cell's own
# contacts pushed over CAN, its reports on the bus, and the board's refusal of a map of other full
# scales; on the built-in board and on the lockstep composition.
foreach(target builtin host)
  add_test(NAME cli.sim.monitor_som_map_${target}
    COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DPYTHON=/usr/bin/python3 -DTARGET=${target}
            -DWORK=${sim_out}/monitor_${target} -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_monitor.cmake)
endforeach()
# Seed 003's data (--descent-data): one straight guarded descent an offset row, 100 contact samples
# each from first contact, as `ftskill som` data (the run column numbers the rows).
sim_cli_test(descent_data_writes_the_contact_samples_of_every_run 0
  "descent data: 4 runs, 4 with contact, 400 samples \\(100 a run from first contact\\)"
  --chamfer none --offsets ${golden_offsets} --descent-data ${sim_out}/descent.csv)
