# The command-line contracts of `ftskill classify` and `ftskill kb` (docs/fuzzy.md, "9. Command line"; docs/conventions.md, "Host program contracts"). The pattern of
# tests/ports/linux/CMakeLists.txt, with stdin, exact-output and file comparisons added.
set(fuzzy_cli_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzzy_cli_out ${CMAKE_CURRENT_BINARY_DIR})
function(fuzzy_cli_test name)
  cmake_parse_arguments(C "" "RC;OUT;INPUT;STDOUT_FILE;COMPARE_A;COMPARE_B;CORRUPT;CORRUPT_OFFSET" "ARGS;BEFORE;FIXTURES_SETUP;FIXTURES_REQUIRED" ${ARGN})
  set(extra "")
  foreach(key INPUT STDOUT_FILE COMPARE_A COMPARE_B CORRUPT CORRUPT_OFFSET)
    if(DEFINED C_${key})
      set(var ${key})
      if(key STREQUAL "STDOUT_FILE")
        set(var EXPECT_STDOUT_FILE)
      endif()
      list(APPEND extra "-D${var}=${C_${key}}")
    endif()
  endforeach()
  if(DEFINED C_OUT)
    list(APPEND extra "-DEXPECT_OUT=${C_OUT}")
  endif()
  if(C_BEFORE)
    string(REPLACE ";" "|" before "$<TARGET_FILE:ftskill>;${C_BEFORE}")
    list(APPEND extra "-DBEFORE=${before}")
  endif()
  string(REPLACE ";" "|" args "$<TARGET_FILE:ftskill>;${C_ARGS}")
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${args}" -DEXPECT_RC=${C_RC} ${extra}
            -P ${PROJECT_SOURCE_DIR}/tests/ports/linux/cli_expect.cmake)
  if(C_FIXTURES_SETUP)
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_SETUP "${C_FIXTURES_SETUP}")
  endif()
  if(C_FIXTURES_REQUIRED)
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED "${C_FIXTURES_REQUIRED}")
  endif()
endfunction()

# ftskill classify
fuzzy_cli_test(classify_names_each_rows_primitive RC 0 ARGS classify ${fuzzy_cli_dir}/rows.csv
  STDOUT_FILE ${fuzzy_cli_dir}/rows.expected)
fuzzy_cli_test(classify_reads_stdin RC 0 ARGS classify - INPUT ${fuzzy_cli_dir}/rows.csv
  STDOUT_FILE ${fuzzy_cli_dir}/rows.expected)
fuzzy_cli_test(classify_limits_set_the_memberships RC 0
  ARGS classify ${fuzzy_cli_dir}/halfway.csv --m-fneg 0.25 --m-fmed 0.75 --m-mneg 0.25 --m-mmed 0.75
  STDOUT_FILE ${fuzzy_cli_dir}/halfway.expected)
fuzzy_cli_test(classify_chamferless_ignores_lateral_forces RC 0
  ARGS classify ${fuzzy_cli_dir}/chamferless.csv --rules chamferless STDOUT_FILE ${fuzzy_cli_dir}/chamferless.expected)
fuzzy_cli_test(classify_chamfered_rules_need_the_lateral_forces RC 0
  ARGS classify ${fuzzy_cli_dir}/chamferless.csv --rules chamfered OUT "^none,0\nX\\+Y\\+,1.000000\n$")
fuzzy_cli_test(classify_bad_value_names_line_and_column RC 3 ARGS classify ${fuzzy_cli_dir}/bad_value.csv
  OUT "bad_value.csv: line 3, column 3: 'abc' is not a number")
fuzzy_cli_test(classify_bad_value_prints_no_partial_output RC 3 ARGS classify ${fuzzy_cli_dir}/bad_value.csv
  OUT "^ftskill classify: [^\n]*\n$")
fuzzy_cli_test(classify_short_row_names_its_line RC 3 ARGS classify ${fuzzy_cli_dir}/bad_count.csv
  OUT "line 3: expected 6 values fx,fy,fz,mx,my,mz, found 5")
fuzzy_cli_test(classify_value_outside_unit_range_fails RC 3 ARGS classify - INPUT ${fuzzy_cli_dir}/bad_kb_value.csv
  OUT "line 1")
fuzzy_cli_test(classify_bad_limit_names_the_option RC 2 ARGS classify - --m-mmed 0.4 INPUT ${fuzzy_cli_dir}/rows.csv
  OUT "--m-mmed: must be above 0.5")
fuzzy_cli_test(classify_bad_rule_set_names_the_option RC 2 ARGS classify - --rules round INPUT ${fuzzy_cli_dir}/rows.csv
  OUT "--rules: 'round'")
fuzzy_cli_test(classify_missing_file_is_named RC 4 ARGS classify /nonexistent/rows.csv OUT "cannot read /nonexistent/rows.csv")

# ftskill kb
set(gvn_csv ${PROJECT_SOURCE_DIR}/docs/data/gvn-pkb.csv)
fuzzy_cli_test(kb_show_given_lists_the_gvn_pkb RC 0 ARGS kb show --given
  OUT "kind given, source hand, 16 entries.*\n  15 +0.5000 +0.5000 +1.0000 +1.0000 +0.5000 +0.5000  Y-\n")
fuzzy_cli_test(kb_given_data_file_matches_the_firmware_table RC 0 ARGS kb export --given STDOUT_FILE ${gvn_csv})
fuzzy_cli_test(kb_import_csv_writes_an_image RC 0 ARGS kb import ${gvn_csv} -o ${fuzzy_cli_out}/gvn.kb
  OUT "wrote .*gvn.kb: 16 entries, kind given, source hand, 228 bytes" FIXTURES_SETUP gvn_image)
fuzzy_cli_test(kb_export_of_an_imported_csv_round_trips RC 0 ARGS kb export ${fuzzy_cli_out}/gvn.kb
  STDOUT_FILE ${gvn_csv} FIXTURES_REQUIRED gvn_image)
fuzzy_cli_test(kb_json_import_builds_the_same_image RC 0
  BEFORE kb export --given --format json -o ${fuzzy_cli_out}/gvn.json
  ARGS kb import ${fuzzy_cli_out}/gvn.json -o ${fuzzy_cli_out}/gvn-from-json.kb
  COMPARE_A ${fuzzy_cli_out}/gvn.kb COMPARE_B ${fuzzy_cli_out}/gvn-from-json.kb FIXTURES_REQUIRED gvn_image)
fuzzy_cli_test(kb_export_json_has_format_and_entries RC 0 ARGS kb export ${fuzzy_cli_out}/gvn.kb --format json
  OUT "\"format\": \"ftskill-kb\".*\"kind\": \"given\"" FIXTURES_REQUIRED gvn_image)
fuzzy_cli_test(kb_corrupt_image_is_refused_with_the_reason RC 3
  BEFORE kb import ${gvn_csv} -o ${fuzzy_cli_out}/corrupt.kb CORRUPT ${fuzzy_cli_out}/corrupt.kb CORRUPT_OFFSET 30
  ARGS kb show ${fuzzy_cli_out}/corrupt.kb OUT "corrupt.kb: image refused: crc mismatch")
fuzzy_cli_test(kb_truncated_image_is_refused RC 3 ARGS kb export ${fuzzy_cli_dir}/truncated.kb
  OUT "image refused: truncated")
fuzzy_cli_test(kb_text_file_is_not_an_image RC 3 ARGS kb show ${gvn_csv} OUT "image refused: bad magic")
fuzzy_cli_test(kb_import_refuses_no_motion_naming_the_line RC 3
  ARGS kb import ${fuzzy_cli_dir}/bad_motion.csv -o ${fuzzy_cli_out}/never.kb OUT "bad_motion.csv: line 3, column 7: 'none'")
fuzzy_cli_test(kb_import_refuses_values_outside_unit_range RC 3
  ARGS kb import ${fuzzy_cli_dir}/bad_kb_value.csv -o ${fuzzy_cli_out}/never.kb OUT "line 2, column 5")
fuzzy_cli_test(kb_show_needs_an_image_or_given RC 2 ARGS kb show OUT "IMAGE or --given")
