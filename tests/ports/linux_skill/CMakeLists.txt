# tests/ports/linux_skill: `ftskill skill` (ports/linux/commands/skill.cpp, ports/linux/skill).
#   cli.skill.*   the command-line contract: help, the classifier's held-out accuracy per SECF, the
#                 events proposed from a demonstration with the seed's imperfections, the graph
#                 learned from sequences A (three times) and B merged at the goal (check_skill.py),
#                 show and export, and the errors (file, line, column; options).
# The data are made at configure time by make_demo.py (deterministic).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(d ${CMAKE_CURRENT_BINARY_DIR}/data)
set(w ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${d} ${w})
set(make ${CMAKE_CURRENT_SOURCE_DIR}/make_demo.py)
foreach(args "samples;--out;${d}/train.csv;--seed;1" "samples;--out;${d}/test.csv;--seed;2"
             "samples;--out;${d}/static.csv;--seed;3;--static-only"
             "demo;--out;${d}/a1.csv;--sequence;A;--seed;1;--truth;${d}/truth_a.json"
             "demo;--out;${d}/a2.csv;--sequence;A;--seed;2" "demo;--out;${d}/a3.csv;--sequence;A;--seed;3"
             "demo;--out;${d}/b1.csv;--sequence;B;--seed;4;--truth;${d}/truth_b.json")
  execute_process(COMMAND ${Python3_EXECUTABLE} ${make} ${args} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_demo.py ${args} failed")
  endif()
endforeach()
file(WRITE ${d}/bad_number.csv "t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz\n0,0,0,0,0,0,0,0,0,0,0,0,0\n0.025,0,0,0,0,abc,0,0,0,0,0,0,0\n")
file(WRITE ${d}/bad_header.csv "t,x,y,z,rx,ry,yaw,fx,fy,fz,mx,my,mz\n")
file(WRITE ${d}/bad_label.csv "fx,fy,fz,mx,my,mz,secf\n0,0,0,0,0,0,no-contact\n0,0,5,0,0,0,floor\n")
file(WRITE ${d}/bad.ev "# edited\n0.000 no-contact\n6.000 right-front-edgee\n")
file(WRITE ${d}/backwards.ev "0.000 no-contact\n6.000 right-front-edge\n5.000 right-side\n")
file(WRITE ${d}/loop.ev "0.000 no-contact\n6.000 right-front-edge\n9.000 no-contact\n12.950 right-bottom\n")

set(expect ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
include(${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_test.cmake)
# skill_cli(NAME ...): ftskill_cli_test(skill NAME ...)
function(skill_cli name)
  ftskill_cli_test(skill ${name} ${ARGN})
endfunction()

# --- help: every subcommand and its options (a contract) ---
skill_cli(help_lists_the_subcommands RC 0 ARGS skill --help SET "-DEXPECT_OUT=train-classifier.*classify.*events.*learn.*show.*export")
skill_cli(events_help_lists_the_options RC 0 ARGS skill events --help SET "-DEXPECT_OUT=--classifier.*--out.*--persist")
skill_cli(learn_help_lists_the_options RC 0 ARGS skill learn --help
  SET "-DEXPECT_OUT=--events.*--classifier.*--out.*--reaction.*--persist.*--linear-speed.*--angular-speed.*--force-limit.*--force-set.*--limit-gain.*--guard-force.*--guard-moment.*--grasp-name")
skill_cli(show_help_lists_the_options RC 0 ARGS skill show --help SET "-DEXPECT_OUT=--png.*--dot.*--timeline")
skill_cli(export_help_lists_the_options RC 0 ARGS skill export --help SET "-DEXPECT_OUT=--board")

# --- the classifier ---
skill_cli(train_classifier_writes_the_image RC 0 MAKES skill_classifier
  ARGS skill train-classifier --data ${d}/train.csv --out ${w}/classifier.bin
  SET "-DEXPECT_OUT=2800 samples, 2 epochs, [0-9]+ of 128 categories, refused 0 \\(full\\)" -DEXPECT_FILE=${w}/classifier.bin)
# Held out: at least 95 % overall and 90 % for every SECF, none unclassified (the data's classes are learned).
skill_cli(classifier_is_accurate_on_held_out_samples_of_every_secf RC 0 NEEDS skill_classifier
  ARGS skill classify --classifier ${w}/classifier.bin --data ${d}/test.csv --json ${w}/accuracy.json
  SET "-DEXPECT_OUT=overall (9[5-9]|100)\\.[0-9] % of 2800 samples, worst SECF (9[0-9]|100)\\.[0-9] %"
      -DEXPECT_FILE=${w}/accuracy.json "-DFILE_MATCH=\"confusion\".*\"overall_accuracy\"")
# With a tiny recall distance and no direction, samples between the trained ones are unclassified.
skill_cli(classifier_calls_far_samples_unclassified RC 0
  ARGS skill classify --classifier ${w}/classifier_raw.bin --data ${d}/test.csv
  SET "-DBEFORE=$<TARGET_FILE:ftskill>|skill|train-classifier|--data|${d}/static.csv|--out|${w}/classifier_raw.bin|--recall-distance|0.0|--direction-floor|0"
      "-DEXPECT_OUT=unclassified.*[1-9][0-9]*\n.*overall")

# --- events ---
foreach(demo a1 a2 a3 b1)
  skill_cli(events_${demo}_proposes_the_intended_sequence RC 0 NEEDS skill_classifier MAKES skill_events_${demo}
    ARGS skill events ${d}/${demo}.csv --classifier ${w}/classifier.bin --out ${w}/${demo}.ev
    SET -DEXPECT_FILE=${w}/${demo}.ev)
endforeach()
# The accidental contact (0.3 s of bottom) and the oscillation right bottom / right side are cut;
# the 50 ms blip is filtered: exactly the four events of sequence A.
skill_cli(events_cut_the_accidental_contact_and_the_oscillation RC 0 NEEDS skill_classifier
  ARGS skill events ${d}/a1.csv --classifier ${w}/classifier.bin --out ${w}/a1_again.ev
  SET "-DEXPECT_OUT=4 events.*no-contact.*right-front-edge.*right-side.*right-bottom"
      -DEXPECT_FILE=${w}/a1_again.ev "-DFILE_MATCH=^# .*\n0\\.000 no-contact\n[0-9.]+ right-front-edge\n[0-9.]+ right-side\n[0-9.]+ right-bottom\n$")

# --- learn, show, export ---
skill_cli(learn_merges_a_and_b_at_the_goal RC 0 MAKES skill_file
  NEEDS skill_events_a1 skill_events_a2 skill_events_a3 skill_events_b1
  ARGS skill learn ${d}/a1.csv ${d}/a2.csv ${d}/a3.csv ${d}/b1.csv --events ${w}/a1.ev ${w}/a2.ev ${w}/a3.ev ${w}/b1.ev
       --classifier ${w}/classifier.bin --out ${w}/skill.json
  SET "-DEXPECT_OUT=2 paths, goal right-bottom.*path 0 \\(primary\\): no-contact right-front-edge right-side right-bottom  \\(3 demonstrations\\).*path 1: no-contact bottom right-front-bottom right-bottom")
add_test(NAME cli.skill.learned_graph_has_the_intended_directions
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_skill.py ${w}/skill.json ${d}/truth_a.json ${d}/truth_b.json)
set_tests_properties(cli.skill.learned_graph_has_the_intended_directions PROPERTIES FIXTURES_REQUIRED skill_file)
skill_cli(show_draws_the_graph_and_the_timeline RC 0 NEEDS skill_file
  ARGS skill show ${w}/skill.json --png ${w}/graph.png --dot ${w}/graph.dot --timeline ${w}/timeline.png
  SET "-DEXPECT_OUT=6 nodes, 2 paths.*right-front-edge +right-side" "-DPNG_FILES=${w}/graph.png|${w}/timeline.png"
      -DEXPECT_FILE=${w}/graph.dot "-DFILE_MATCH=digraph skill.*\"no-contact\" -> \"bottom\"")
skill_cli(export_writes_the_board_image RC 0 NEEDS skill_file
  ARGS skill export ${w}/skill.json --board ${w}/skill.bin
  SET "-DEXPECT_OUT=skill image: [0-9]+ bytes \\(at most 4378\\), 6 nodes, 2 paths" -DEXPECT_FILE=${w}/skill.bin)

# --- errors: file, line and column (exit 3); options (exit 2) ---
skill_cli(bad_number_in_a_log_names_file_line_and_column RC 3 NEEDS skill_classifier
  ARGS skill events ${d}/bad_number.csv --classifier ${w}/classifier.bin --out ${w}/x.ev
  SET "-DEXPECT_OUT=bad_number.csv:3:15: 'abc' is not a number")
skill_cli(bad_header_names_the_column RC 3 NEEDS skill_classifier
  ARGS skill events ${d}/bad_header.csv --classifier ${w}/classifier.bin --out ${w}/x.ev
  SET "-DEXPECT_OUT=bad_header.csv:1:15: header: expected column 'rz'")
skill_cli(bad_label_names_file_line_and_column RC 3 ARGS skill train-classifier --data ${d}/bad_label.csv --out ${w}/x.bin
  SET "-DEXPECT_OUT=bad_label.csv:3:13: 'floor' is no SECF name")
skill_cli(bad_event_secf_names_file_line_and_column RC 3 NEEDS skill_classifier
  ARGS skill learn ${d}/a1.csv --events ${d}/bad.ev --classifier ${w}/classifier.bin --out ${w}/x.json
  SET "-DEXPECT_OUT=bad.ev:3:7: 'right-front-edgee' is no SECF name")
skill_cli(events_going_backwards_are_refused RC 3 NEEDS skill_classifier
  ARGS skill learn ${d}/a1.csv --events ${d}/backwards.ev --classifier ${w}/classifier.bin --out ${w}/x.json
  SET "-DEXPECT_OUT=backwards.ev:3:1: time does not increase")
skill_cli(a_loop_in_the_events_is_refused RC 3 NEEDS skill_classifier
  ARGS skill learn ${d}/a1.csv --events ${d}/loop.ev --classifier ${w}/classifier.bin --out ${w}/x.json
  SET "-DEXPECT_OUT=loop.ev: event 3: no-contact is already an event \\(a loop")
skill_cli(a_bad_reaction_names_the_option RC 2 NEEDS skill_classifier
  ARGS skill learn ${d}/a1.csv --events ${d}/loop.ev --classifier ${w}/classifier.bin --out ${w}/x.json --reaction wait
  SET "-DEXPECT_OUT=--reaction")
skill_cli(set_value_above_the_limit_names_the_options RC 2 NEEDS skill_classifier
  ARGS skill learn ${d}/a1.csv --events ${w}/a1.ev --classifier ${w}/classifier.bin --out ${w}/x.json --force-set 9
  SET "-DEXPECT_OUT=--force-set/--force-limit")
