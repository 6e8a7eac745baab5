# tests/ports/linux_som: `ftskill som` (ports/linux/commands/som.cpp, ports/linux/som).
#   cli.som.*       the command-line contract of each subcommand: what it writes, its figures on
#                   data whose classes are well apart, and its errors (file, line, column; options)
#   agree.som.*     against R kohonen (agree_with_kohonen.sh; skipped when R/kohonen is missing)
#   bench.som.*     host training speed against R kohonen, side by side (bench_vs_kohonen.sh)
# The data are made at configure time by make_data.py (deterministic): six contact states far
# apart (centres within +-30 N and +-1.5 N m, noise 3 % of a full scale), four runs each.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(d ${CMAKE_CURRENT_BINARY_DIR}/data)
set(w ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${d} ${w})
set(make ${CMAKE_CURRENT_SOURCE_DIR}/make_data.py)
foreach(args "${d}/train.csv;--seed;1;--dat;${d}/train.dat" "${d}/test.csv;--seed;2;--dat;${d}/test.dat"
             "${d}/novel.csv;--seed;3;--centre-seed;2000;--runs;2" "${d}/unlabelled.csv;--seed;4;--no-labels")
  execute_process(COMMAND ${Python3_EXECUTABLE} ${make} ${args} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_data.py ${args} failed")
  endif()
endforeach()
file(WRITE ${d}/bad_number.csv "fx,fy,fz,mx,my,mz,label\n1,2,3,0.1,0.2,0.3,a\n1,abc,3,0.1,0.2,0.3,a\n")
file(WRITE ${d}/ragged.csv "fx,fy,fz,mx,my,mz\n1,2,3,0.1,0.2,0.3\n\n1,2,3,0.1,0.2\n")
file(WRITE ${d}/no_mz.csv "fx,fy,fz,mx,my,label\n1,2,3,0.1,0.2,a\n")
file(WRITE ${d}/bad.dat "6\n0.1 0.2 0.3 0.1 0.2 0.3 a\n# a comment\n0.1 0.2 x 0.1 0.2 0.3 a\n")
file(WRITE ${d}/bad.cod "6 rect 2 1 bubble\n0.1 0.2 0.3 0.1 0.2 0.3\n0.1 0.2 0.3 0.1 7.5 0.3\n")
file(WRITE ${d}/bad_time.csv "fx,fy,fz,mx,my,mz,t_ms\n1,2,3,0.1,0.2,0.3,0\n1,2,3,0.1,0.2,0.3,-5\n")
file(WRITE ${d}/extra.csv "fx,fy,fz,mx,my,mz,angle,label,run\n1,2,3,0.1,0.2,0.3,5,a,1\n-1,2,3,0.1,-0.2,0.3,-5,b,1\n2,2,3,0.1,0.2,0.3,4,a,2\n")

set(expect ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
include(${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_test.cmake)
# som_cli(NAME ...): ftskill_cli_test(som NAME ...)
function(som_cli name)
  ftskill_cli_test(som ${name} ${ARGN})
endfunction()

# --- help: every subcommand and its options (a contract) ---
som_cli(help_lists_the_subcommands RC 0 ARGS som --help SET "-DEXPECT_OUT=train.*label.*eval.*classify.*export.*plot")
som_cli(plot_help_lists_the_options RC 0 ARGS som plot --help SET "-DEXPECT_OUT=--map.*--data.*--run.*--out")
som_cli(train_help_lists_the_options RC 0 ARGS som train --help
  SET "-DEXPECT_OUT=--data.*--size.*--topology.*--neighbourhood.*--init.*--order.*--tune.*--seed.*--scale.*--out")
som_cli(label_help_lists_the_options RC 0 ARGS som label --help
  SET "-DEXPECT_OUT=--map.*--data.*--mu.*--mu-quantile.*--mu-margin.*--no-windows.*--window-quantile.*--window-margin.*--required-share.*--out")
som_cli(eval_help_lists_the_options RC 0 ARGS som eval --help SET "-DEXPECT_OUT=--map.*--data.*--json")
som_cli(classify_help_lists_the_options RC 0 ARGS som classify --help SET "-DEXPECT_OUT=--map.*--data")
som_cli(export_help_lists_the_options RC 0 ARGS som export --help SET "-DEXPECT_OUT=--map.*--board")

# --- train ---
# The map the other tests use: 22 x 15 rect bubble, two phases. It writes our JSON with its shape,
# the inputs' scaling and one entry a unit; no progress bar when stderr is not a terminal.
som_cli(train_writes_the_json_map RC 0 MAKES som_map
  ARGS som train --data ${d}/train.csv --size 22x15 --topology rect --neighbourhood bubble --init random
       --order 1000,0.05,10 --tune 4000,0.02,3 --seed 7 --scale fullscale --out ${w}/map.json
  SET "-DEXPECT_OUT=map 22 x 15 rect, 6 inputs \\(fx,fy,fz,mx,my,mz\\).*training 5000 steps in.*quantization error"
      "-DNOT_OUT=training \\[" -DEXPECT_FILE=${w}/map.json
      "-DFILE_MATCH=\"format\": \"ftskill-som-map\".*\"full_scale\": 40.0.*\"name\": \"fx\".*\"topology\": \"rect\".*\"units\": \\[")
# The same run twice gives the same map (seeded initial weights and sample order).
som_cli(train_is_repeatable RC 0 NEEDS som_map
  ARGS som train --data ${d}/train.csv --size 22x15 --topology rect --neighbourhood bubble --init random
       --order 1000,0.05,10 --tune 4000,0.02,3 --seed 7 --scale fullscale --out ${w}/map_again.json
  SET -DCOMPARE_A=${w}/map.json -DCOMPARE_B=${w}/map_again.json)
# Another seed, another map.
add_test(NAME cli.som.train_seed_changes_the_map
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${CMAKE_COMMAND}|-E|compare_files|${w}/map.json|${w}/map_seed8.json" -DEXPECT_RC=1
          "-DBEFORE=$<TARGET_FILE:ftskill>|som|train|--data|${d}/train.csv|--size|22x15|--seed|8|--order|1000,0.05,10|--tune|4000,0.02,3|--out|${w}/map_seed8.json"
          -P ${expect})
set_tests_properties(cli.som.train_seed_changes_the_map PROPERTIES FIXTURES_REQUIRED som_map)
# SOM_PAK: a .dat in, a .cod out, hexa and gaussian, linear initialisation.
som_cli(train_dat_to_cod RC 0 MAKES som_cod
  ARGS som train --data ${d}/train.dat --size 10x8 --topology hexa --neighbourhood gaussian --init linear
       --order 500,0.05,4 --tune 1000,0.02,2 --out ${w}/map.cod
  SET -DEXPECT_FILE=${w}/map.cod "-DFILE_MATCH=^6 hexa 10 8 gaussian\n-?[0-9.e-]+ -?[0-9.e-]+ -?[0-9.e-]+ -?[0-9.e-]+ -?[0-9.e-]+ -?[0-9.e-]+\n")
som_cli(cod_map_is_read_back RC 0 NEEDS som_cod ARGS som eval --map ${w}/map.cod --data ${d}/test.dat
  SET "-DEXPECT_OUT=quantization error")
som_cli(train_zscore_with_an_extra_input RC 0
  ARGS som train --data ${d}/extra.csv --size 3x2 --scale zscore --order 30,0.1,2 --tune 30,0.05,1 --out ${w}/extra.json
  SET "-DEXPECT_OUT=7 inputs \\(fx,fy,fz,mx,my,mz,angle\\)" -DEXPECT_FILE=${w}/extra.json "-DFILE_MATCH=\"name\": \"angle\".*\"scaling\": \"zscore\"")
# Bad options name the option (exit 2).
som_cli(train_bad_size_names_the_option RC 2 ARGS som train --data ${d}/train.csv --size 22y15 --out ${w}/x.json SET "-DEXPECT_OUT=--size")
som_cli(train_bad_order_alpha_names_the_option RC 2 ARGS som train --data ${d}/train.csv --size 4x4 --order 100,2,3 --out ${w}/x.json
  SET "-DEXPECT_OUT=--order: alpha '2'")
som_cli(train_bad_tune_radius_names_the_option RC 2 ARGS som train --data ${d}/train.csv --size 4x4 --tune 100,0.02,0.5 --out ${w}/x.json
  SET "-DEXPECT_OUT=--tune: radius '0.5'")
som_cli(train_bad_phase_form_names_the_option RC 2 ARGS som train --data ${d}/train.csv --size 4x4 --order 100,0.05 --out ${w}/x.json
  SET "-DEXPECT_OUT=--order: '100,0.05' is not STEPS,ALPHA,RADIUS")
som_cli(train_bad_topology_names_the_option RC nonzero ARGS som train --data ${d}/train.csv --size 4x4 --topology tri --out ${w}/x.json
  SET "-DEXPECT_OUT=--topology")
som_cli(train_bad_scale_names_the_option RC nonzero ARGS som train --data ${d}/train.csv --size 4x4 --scale log --out ${w}/x.json
  SET "-DEXPECT_OUT=--scale")
som_cli(train_missing_data_names_the_option RC nonzero ARGS som train --data ${d}/no_such.csv --size 4x4 --out ${w}/x.json
  SET "-DEXPECT_OUT=--data")
# Bad data name file, line and column (exit 3), before anything is trained.
som_cli(bad_number_names_line_and_column RC 3 ARGS som train --data ${d}/bad_number.csv --size 4x4 --out ${w}/x.json
  SET "-DEXPECT_OUT=bad_number.csv: line 3, column 2: 'abc' is not a number")
som_cli(ragged_row_names_line_and_column RC 3 ARGS som train --data ${d}/ragged.csv --size 4x4 --out ${w}/x.json
  SET "-DEXPECT_OUT=ragged.csv: line 4, column 6: 5 columns, expected 6")
som_cli(missing_column_is_named RC 3 ARGS som train --data ${d}/no_mz.csv --size 4x4 --out ${w}/x.json
  SET "-DEXPECT_OUT=no_mz.csv: line 1, column 1: no column 'mz'")
som_cli(bad_dat_value_names_line_and_column RC 3 ARGS som train --data ${d}/bad.dat --size 4x4 --out ${w}/x.json
  SET "-DEXPECT_OUT=bad.dat: line 4, column 3: 'x' is not a number")
som_cli(bad_cod_weight_names_line_and_column RC 3 ARGS som eval --map ${d}/bad.cod --data ${d}/test.csv
  SET "-DEXPECT_OUT=bad.cod: line 3, column 5: weight 7.5 is outside")
som_cli(eval_data_without_the_maps_column_is_named RC 3 NEEDS som_map ARGS som eval --map ${w}/map.json --data ${d}/no_mz.csv
  SET "-DEXPECT_OUT=no_mz.csv: line 1, column 1: no column 'mz'")

# --- label ---
# Every unit that wins a sample gets the majority label; the others stay unlabelled and are
# counted; mu comes from the documented rule (or --mu).
som_cli(label_labels_by_majority_and_sets_mu RC 0 NEEDS som_map MAKES som_labelled
  ARGS som label --map ${w}/map.json --data ${d}/train.csv --out ${w}/labelled.json
  SET "-DEXPECT_OUT=labelled [0-9]+ of 330 units from 1200 samples; unlabelled units [0-9]+.*s1 +[1-9][0-9]* units, active 0-14[0-9] ms after first contact\n.*s6 +[1-9][0-9]* units.*mu 0\\.[0-9]+ full scales \\([0-9]+ LSB\\): 1.5 x the 0.99 quantile"
      -DEXPECT_FILE=${w}/labelled.json "-DFILE_MATCH=\"labels\": \\[[^]]*\"s1\".*\"mu_lsb\": [0-9]+.*\"windows\": \\[.*\"earliest_ms\": 0,.*\"label\": \"s1\",.*\"latest_ms\": 14[0-9],.*\"required\": false")
som_cli(label_mu_is_overridable RC 0 NEEDS som_map ARGS som label --map ${w}/map.json --data ${d}/train.csv --mu 0.25 --out ${w}/mu.json
  SET "-DEXPECT_OUT=mu 0.250000 full scales \\(4096 LSB\\): set by --mu")
som_cli(label_needs_labelled_samples RC 3 NEEDS som_map ARGS som label --map ${w}/map.json --data ${d}/unlabelled.csv --out ${w}/x.json
  SET "-DEXPECT_OUT=no label column")

# --- eval ---
# Held-out runs of the trained states: every run named right, nearly every sample, none unknown.
set(ev ${w}/eval.json)
som_cli(eval_json_has_the_contract_fields RC 0 NEEDS som_labelled MAKES som_eval
  ARGS som eval --map ${w}/labelled.json --data ${d}/test.csv --json ${ev}
  SET "-DEXPECT_OUT=samples 1200, labelled 1200, runs 24.*accuracy by sample (9[0-9]|100)\\.[0-9][0-9]% .*by run 100\\.00% \\(24/24\\).*runs flagged unknown 0/24.*confusion"
      -DEXPECT_FILE=${ev}
      "-DFILE_MATCH=\"accuracy_by_run\": 1.0,.*\"accuracy_by_sample\": (0\\.9[0-9]*|1\\.0),.*\"confusion\": \\{.*\"quantization_error\": 0\\.[0-9]+,.*\"runs\": 24,.*\"runs_flagged_unknown\": 0,.*\"topographic_error\": 0\\.[0-9]+,.*\"unknown_rate\": 0\\.0")
# States never trained on are unknown, not a wrong label: every run of them is flagged.
# The regions' timing windows (seed 003 §5.2): the held-out runs keep to them; the same runs coming
# 10 s late after first contact (a t_ms column) raise a timing alarm each; a map labelled with
# --no-windows has none.
som_cli(eval_runs_on_time_raise_no_timing_alarm RC 0 NEEDS som_labelled ARGS som eval --map ${w}/labelled.json --data ${d}/test.csv
  SET "-DEXPECT_OUT=runs with a timing alarm 0/24")
som_cli(eval_runs_out_of_their_windows_raise_a_timing_alarm RC 0 NEEDS som_labelled
  ARGS som eval --map ${w}/labelled.json --data ${w}/late.csv --json ${w}/late.json
  SET -DBEFORE=${Python3_EXECUTABLE}|${CMAKE_CURRENT_SOURCE_DIR}/shift_times.py|${d}/test.csv|${w}/late.csv|10000
      "-DEXPECT_OUT=accuracy by sample (9[0-9]|100)\\..*runs with a timing alarm 24/24" -DEXPECT_FILE=${w}/late.json
      "-DFILE_MATCH=\"timing_outside\": 1,.*\"runs_with_timing_alarm\": 24,")
som_cli(label_without_windows RC 0 NEEDS som_map ARGS som label --map ${w}/map.json --data ${d}/train.csv --no-windows --out ${w}/nowin.json
  SET "-DNOT_OUT=active [0-9]" -DEXPECT_FILE=${w}/nowin.json "-DFILE_MATCH=\"window_ms\": [0-9]+\n}\n$")
som_cli(data_with_a_bad_time_names_line_and_column RC 3 NEEDS som_labelled ARGS som eval --map ${w}/labelled.json --data ${d}/bad_time.csv
  SET "-DEXPECT_OUT=bad_time.csv: line 3, column 7: '-5' is not a time in ms")
som_cli(eval_untrained_states_are_unknown RC 0 NEEDS som_labelled ARGS som eval --map ${w}/labelled.json --data ${d}/novel.csv
  SET "-DEXPECT_OUT=unknown (9[0-9]|100)\\.[0-9][0-9]%.*runs flagged unknown 12/12")

# --- classify ---
som_cli(classify_writes_one_line_a_sample RC 0 NEEDS som_labelled ARGS som classify --map ${w}/labelled.json --data ${d}/test.csv
  SET "-DEXPECT_OUT=^unit_x,unit_y,label,distance,unknown\n([0-9]+,[0-9]+,(s[1-6])?,[0-9]+\\.[0-9]+,[01]\n)+$")

# --- export ---
som_cli(export_writes_the_board_image RC 0 NEEDS som_labelled MAKES som_image
  ARGS som export --map ${w}/labelled.json --board ${w}/map.som
  SET "-DEXPECT_OUT=board image .*map.som: [0-9]+ bytes, 22 x 15 x 6, 6 labels, layout version 2" -DEXPECT_FILE=${w}/map.som "-DFILE_MATCH=^SOMI")
# The board image is the same map: eval on it writes the same figures as on the JSON.
som_cli(board_image_evaluates_as_the_json_map RC 0 NEEDS "som_image;som_eval"
  ARGS som eval --map ${w}/map.som --data ${d}/test.csv --json ${w}/eval_image.json
  SET -DCOMPARE_A=${ev} -DCOMPARE_B=${w}/eval_image.json)
som_cli(corrupt_board_image_is_refused RC 3 NEEDS som_image
  ARGS som eval --map ${w}/map_corrupt.som --data ${d}/test.csv
  SET -DBEFORE=${CMAKE_COMMAND}|-E|copy|${w}/map.som|${w}/map_corrupt.som -DCORRUPT=${w}/map_corrupt.som -DCORRUPT_OFFSET=300
      "-DEXPECT_OUT=map_corrupt.som: not a map image the board would take: CRC-32 does not check")
som_cli(export_refuses_a_map_beyond_the_board RC 3
  ARGS som export --map ${w}/wide.json --board ${w}/wide.som
  SET -DBEFORE=$<TARGET_FILE:ftskill>|som|train|--data|${d}/train.csv|--size|40x4|--order|10,0.05,2|--tune|10,0.02,1|--out|${w}/wide.json
      "-DEXPECT_OUT=a 40 x 4 map does not fit the board's 32 x 32 units")

# --- plot ---
som_cli(plot_writes_the_map_pictures RC 0 NEEDS som_labelled ARGS som plot --map ${w}/labelled.json --out ${w}/plots_map
  SET "-DPNG_FILES=${w}/plots_map/umatrix.png|${w}/plots_map/labels.png" "-DNOT_OUT=activation.png")
som_cli(plot_with_data_draws_the_run RC 0 NEEDS som_labelled
  ARGS som plot --map ${w}/labelled.json --data ${d}/test.csv --run test.csv:3_1 --out ${w}/plots_run
  SET "-DPNG_FILES=${w}/plots_run/umatrix.png|${w}/plots_run/labels.png|${w}/plots_run/activation.png|${w}/plots_run/trace.png"
      -DEXPECT_FILE=${w}/plots_run/trace.dat "-DFILE_MATCH=^([-0-9.]+ [-0-9.]+ [0-9]+\n)+$")
som_cli(plot_unknown_run_names_the_option RC 2 NEEDS som_labelled
  ARGS som plot --map ${w}/labelled.json --data ${d}/test.csv --run nope --out ${w}/plots_nope SET "-DEXPECT_OUT=--run: no run 'nope'")

# --- against R kohonen, and the speed goal ---
add_test(NAME agree.som.kohonen_quantization_and_topographic_error
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/agree_with_kohonen.sh $<TARGET_FILE:ftskill> ${w}/agree)
set_tests_properties(agree.som.kohonen_quantization_and_topographic_error PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" TIMEOUT 600)
# The speed goal holds for the optimised build; a sanitizer build (host-asan: no optimisation, every
# access checked) runs it for the figures only, without the goal.
set(som_speed_goal 3)
if(FTSKILL_SANITIZE)
  set(som_speed_goal 0)
endif()
add_test(NAME bench.som.train_vs_kohonen
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bench_vs_kohonen.sh $<TARGET_FILE:ftskill> ${w}/bench 20 ${som_speed_goal})
set_tests_properties(bench.som.train_vs_kohonen PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" TIMEOUT 600 RUN_SERIAL TRUE)

# --- the planar peg of seed 003 section 4 (ports/linux/som/planar_peg.hpp) ---
ftskill_add_cpputest(test_planar_peg SOURCES planar_peg_test.cpp LINK ftskill_som)
som_cli(planar_states_help_lists_the_options RC 0 ARGS som planar-states --help
  SET "-DEXPECT_OUT=--out.*--states.*--samples.*--seed.*--peg-width.*--peg-length.*--clearance.*--depth.*--max-angle.*--no-angle.*--force.*--noise")
som_cli(planar_states_writes_every_state_and_its_mirror RC 0
  ARGS som planar-states --out ${w}/planar.csv --states p1-p2,p6' --samples 3 --seed 4
  SET "-DEXPECT_OUT=planar peg: 5 states x 3 samples" -DEXPECT_FILE=${w}/planar.csv
      "-DFILE_MATCH=^fx,fy,fz,mx,my,mz,angle,label\n([-0-9.]+,0,[-0-9.]+,0,[-0-9.]+,0,[-0-9.]+,p1\n)+([^\n]+,p1'\n)+([^\n]+,p2\n)+([^\n]+,p2'\n)+([^\n]+,p6'\n)+$")
som_cli(planar_states_without_the_angle RC 0 ARGS som planar-states --out ${w}/planar_ft.csv --states p4 --samples 2 --no-angle
  SET -DEXPECT_FILE=${w}/planar_ft.csv "-DFILE_MATCH=^fx,fy,fz,mx,my,mz,label\n[-0-9.]+,0,[-0-9.]+,0,[-0-9.]+,0,p4\n[-0-9.]+,0,[-0-9.]+,0,[-0-9.]+,0,p4\n$")
som_cli(planar_states_bad_state_names_the_option RC 2 ARGS som planar-states --out ${w}/x.csv --states p1,p7
  SET "-DEXPECT_OUT=--states: 'p7' is not a state")
som_cli(planar_states_bad_range_names_the_option RC 2 ARGS som planar-states --out ${w}/x.csv --states p4-p2
  SET "-DEXPECT_OUT=--states: 'p4-p2' is not a range")
som_cli(planar_states_bad_force_names_the_option RC 2 ARGS som planar-states --out ${w}/x.csv --force 5,2
  SET "-DEXPECT_OUT=--force: wants MIN,MAX")
# Fig. 6 of the seed, in this model (ports/linux/som/seed_experiments.sh, the main job's run): with
# F/T only the pairs the seed names overlap; with the angle they separate.
# Sections 5-6 in the square-peg cell: the held-out runs named at 90 % or better, no false alarm,
# the untrained error classes flagged (the same run makes both tables).
add_test(NAME seed.som.experiments
  COMMAND sh ${PROJECT_SOURCE_DIR}/ports/linux/som/seed_experiments.sh $<TARGET_FILE:ftskill> ${w}/seed)
set_tests_properties(seed.som.experiments PROPERTIES TIMEOUT 900 FIXTURES_SETUP som_seed)
add_test(NAME seed.som.planar_peg_fig6_overlaps_and_the_angle_separates_them
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_planar.py ${w}/seed/planar/table.json)
add_test(NAME seed.som.insertion_errors_named_by_run_and_untrained_classes_flagged
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_insertion.py ${w}/seed/insertion/table.json)
set_tests_properties(seed.som.planar_peg_fig6_overlaps_and_the_angle_separates_them
  seed.som.insertion_errors_named_by_run_and_untrained_classes_flagged PROPERTIES FIXTURES_REQUIRED som_seed)
