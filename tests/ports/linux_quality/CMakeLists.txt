# tests/ports/linux_quality: the command-line contract of `ftskill quality`
# (ports/linux/commands/quality.cpp; docs/compliance.md, "ftskill quality"): the scores of known
# steps, the rules file and the board image written and read back as the same table, an edited
# table changing the score, the plots, and every bad input named with its exit status.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(d ${CMAKE_CURRENT_BINARY_DIR}/data)
set(w ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${d} ${w})
# Three steps: the best (no force, a full step at the bottom), the worst (forces at the 10 N
# stop, no progress at the entry) and one in between; their scores (docs/compliance.md) in
# steps.expected.
file(WRITE ${d}/steps.csv "fy,fz,z,dz\n0,0,30,1.6\n# a comment line\n\n10,10,0,0\n1.0,6.0,12,0.9\n")
file(WRITE ${d}/steps.expected
  "fy,fz,z,dz,a,b,quality\n0,0,30,1.6,0.000000,0.000000,0.000000\n10,10,0,0,-1.000000,-1.000000,-1.000000\n1.0,6.0,12,0.9,-0.611111,-0.416667,-0.616667\n")
# The same steps with the columns in another order and an extra column (ignored).
file(WRITE ${d}/reordered.csv "step,dz,z,fz,fy\n1,1.6,30,0,0\n2,0,0,10,10\n3,0.9,12,6.0,1.0\n")
file(WRITE ${d}/no_dz.csv "fy,fz,z\n1,2,3\n")
file(WRITE ${d}/bad_number.csv "fy,fz,z,dz\n1,2,3,0.5\n1,abc,3,0.5\n")
file(WRITE ${d}/short_row.csv "fy,fz,z,dz\n1,2,3,0.5\n1,2,3\n")
file(WRITE ${d}/not_rules.json "{\"format\": \"something-else\"}\n")

set(expect ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
set(edit ${Python3_EXECUTABLE}|${CMAKE_CURRENT_SOURCE_DIR}/edit_rules.py|$<TARGET_FILE:ftskill>)
include(${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_test.cmake)
# quality_cli(NAME ...): ftskill_cli_test(quality NAME ...)
function(quality_cli name)
  ftskill_cli_test(quality ${name} ${ARGN})
endfunction()

quality_cli(help_lists_the_options RC 0 ARGS quality --help
  SET "-DEXPECT_OUT=--rules.*--data.*--plots.*--write-rules.*--write-image")
quality_cli(nothing_to_do_is_a_usage_error RC 2 ARGS quality SET "-DEXPECT_OUT=nothing to do")

# --- scoring ---
quality_cli(scores_steps_with_the_default_table RC 0 ARGS quality --data ${d}/steps.csv
  SET -DEXPECT_STDOUT_FILE=${d}/steps.expected "-DEXPECT_OUT=3 steps, mean quality -0.5389, worst -1.0000 \\(line 5\\), rules revision 1")
quality_cli(reads_the_columns_in_any_order RC 0 ARGS quality --data ${d}/reordered.csv
  SET "-DEXPECT_OUT=fy,fz,z,dz,a,b,quality\n0,0,30,1.6,0.000000,0.000000,0.000000\n10,10,0,0,-1.000000,-1.000000,-1.000000\n1.0,6.0,12,0.9,")

# --- the rules file and the image: written, read back, the same scores ---
quality_cli(write_rules_writes_the_json_table RC 0 MAKES quality_rules ARGS quality --write-rules ${w}/rules.json
  SET -DEXPECT_FILE=${w}/rules.json
      "-DFILE_MATCH=\"format\": \"ftskill-quality-rules\".*\"forces\".*\"VG\": \\[0.0, 0.0, 2.5\\].*\"table\": \\[\n +\"VG G  M  B  VB\".*\"progress\".*\"score\"")
quality_cli(written_rules_score_as_the_default RC 0 NEEDS quality_rules ARGS quality --rules ${w}/rules.json --data ${d}/steps.csv
  SET -DEXPECT_STDOUT_FILE=${d}/steps.expected)
quality_cli(write_image_writes_the_board_image RC 0 MAKES quality_image NEEDS quality_rules
  ARGS quality --rules ${w}/rules.json --write-image ${w}/rules.img SET -DEXPECT_FILE=${w}/rules.img "-DFILE_MATCH=^QRUL")
quality_cli(the_board_image_scores_as_the_default RC 0 NEEDS quality_image ARGS quality --rules ${w}/rules.img --data ${d}/steps.csv
  SET -DEXPECT_STDOUT_FILE=${d}/steps.expected)
quality_cli(image_written_twice_is_identical RC 0 NEEDS quality_image ARGS quality --write-image ${w}/default.img
  SET -DCOMPARE_A=${w}/rules.img -DCOMPARE_B=${w}/default.img)
quality_cli(a_corrupt_image_is_refused_by_its_crc RC 3
  ARGS quality --rules ${w}/corrupt.img --data ${d}/steps.csv
  SET "-DBEFORE=$<TARGET_FILE:ftskill>|quality|--write-image|${w}/corrupt.img" -DCORRUPT=${w}/corrupt.img -DCORRUPT_OFFSET=200
      "-DEXPECT_OUT=corrupt.img: rules image refused: CRC-32 does not check")

# --- an edited table ---
quality_cli(an_edited_rule_changes_the_score RC 0 ARGS quality --rules ${w}/pessimist.json --data ${d}/steps.csv
  SET "-DBEFORE=${edit}|${w}/pessimist.json|score|row|0|VB VB VB VB VB"
      "-DEXPECT_OUT=^fy,fz,z,dz,a,b,quality\n0,0,30,1.6,0.000000,0.000000,-1.000000\n.*rules revision 2")
quality_cli(out_of_order_breakpoints_are_refused RC 3 ARGS quality --rules ${w}/disordered.json --data ${d}/steps.csv
  SET "-DBEFORE=${edit}|${w}/disordered.json|forces|term|0|M|2.5|8|7.5"
      "-DEXPECT_OUT=disordered.json: systems.forces input fy term M: the board would refuse it: breakpoints out of order")
quality_cli(an_unknown_grade_is_named RC 3 ARGS quality --rules ${w}/bad_grade.json --data ${d}/steps.csv
  SET "-DBEFORE=${edit}|${w}/bad_grade.json|progress|row|2|VG G M B XX"
      "-DEXPECT_OUT=systems.progress.rules.table\\[2\\]: 'XX' is not one of VG, G, M, B, VB")
quality_cli(a_file_that_is_not_a_rules_file_is_refused RC 3 ARGS quality --rules ${d}/not_rules.json --data ${d}/steps.csv
  SET "-DEXPECT_OUT=not_rules.json: format: not a rules file")

# --- bad data ---
quality_cli(a_missing_column_is_named RC 3 ARGS quality --data ${d}/no_dz.csv
  SET "-DEXPECT_OUT=no_dz.csv: line 1: the header has no column 'dz'" "-DNOT_OUT=quality\n")
quality_cli(a_value_that_is_not_a_number_is_named RC 3 ARGS quality --data ${d}/bad_number.csv
  SET "-DEXPECT_OUT=bad_number.csv: line 3, column 'fz': 'abc' is not a number" "-DNOT_OUT=a,b,quality")
quality_cli(a_row_with_the_wrong_number_of_fields_is_named RC 3 ARGS quality --data ${d}/short_row.csv
  SET "-DEXPECT_OUT=short_row.csv: line 3: 3 fields, the header has 4")
quality_cli(a_missing_data_file_is_a_usage_error RC nonzero ARGS quality --data ${d}/no_such.csv SET "-DEXPECT_OUT=no_such.csv")

# --- plots: the layer-1 surfaces (the seed's Fig. 7) and layer 2 ---
quality_cli(plots_draw_the_output_surfaces RC 0 ARGS quality --plots ${w}/plots
  SET "-DPNG_FILES=${w}/plots/layer1_forces.png|${w}/plots/layer1_progress.png|${w}/plots/layer2_score.png"
      -DEXPECT_FILE=${w}/plots/layer1_forces.dat "-DFILE_MATCH=^0 0 0.000000\n")
