# Command-line contract of `ftskill fam` (ports/linux/commands/fam.cpp): options, messages that
# name the bad line and column, JSON fields. Same pattern as tests/ports/linux (cli_expect.cmake).

set(data ${PROJECT_SOURCE_DIR}/tests/data/artmap)
set(train ${data}/circle_train_100.csv)
set(grid ${data}/circle_test_grid.csv)

ftskill_cli_test(fam.help_lists_the_options RC 0 ARGS fam --help
  OUT "--rho-a.*--rho-b.*--rho-map.*--alpha.*--beta.*--epochs.*--capacity.*--json")
ftskill_cli_test(fam.main_help_lists_fam RC 0 ARGS --help OUT "fam +Train and test")
# Circle-in-the-square, 100 points, one epoch, fast learning, rho_a 0 (Carpenter et al. 1992):
# published 88.6% with 12 categories; one training set varies by several points (see
# tests/firmware/artmap), so the check is a wide band, 80-95%, and two ARTb classes.
ftskill_cli_test(fam.circle_prints_accuracy_and_categories RC 0
  ARGS fam --train ${train} --test ${grid} --rho-a 0 --epochs 1
  OUT "test accuracy (8[0-9]|9[0-4])\\.[0-9][0-9]% \\([0-9]+/2500\\).*train accuracy [0-9]+\\.[0-9][0-9]% \\([0-9]+/100\\).*categories ARTa [0-9]+ of 4096, ARTb 2")
set(json ${CMAKE_CURRENT_BINARY_DIR}/fam.json)
ftskill_cli_test(fam.json_has_the_contract_fields RC 0
  ARGS fam --train ${train} --test ${grid} --rho-a 0 --epochs 1 --json ${json}
  FILE ${json}
  FILE_MATCH "\"categories_a\": [0-9]+,.*\"categories_b\": 2,.*\"refused\": 0,.*\"test_accuracy\": 0\\.(8|9)[0-9]*,.*\"train_accuracy\": [01]")
set(json_full ${CMAKE_CURRENT_BINARY_DIR}/fam_full.json)
ftskill_cli_test(fam.capacity_refusals_are_counted RC 0
  ARGS fam --train ${train} --test ${grid} --rho-a 0 --capacity 2 --json ${json_full}
  FILE ${json_full} FILE_MATCH "\"categories_a\": 2,.*\"refused\": [1-9]")
ftskill_cli_test(fam.bad_number_names_line_and_column RC 3
  ARGS fam --train ${data}/bad_number.csv --test ${grid} OUT "bad_number.csv: line 2, column 2: 'abc' is not a number")
ftskill_cli_test(fam.feature_outside_unit_range_is_named RC 3
  ARGS fam --train ${data}/bad_range.csv --test ${grid} OUT "bad_range.csv: line 3, column 2: feature 1.5 is outside")
ftskill_cli_test(fam.ragged_row_is_named RC 3
  ARGS fam --train ${data}/bad_columns.csv --test ${grid} OUT "bad_columns.csv: line 2, column 3: 4 columns, expected 3")
ftskill_cli_test(fam.bad_label_is_named RC 3
  ARGS fam --train ${data}/bad_label.csv --test ${grid} OUT "bad_label.csv: line 2, column 3: label 'x' is not an integer")
ftskill_cli_test(fam.test_file_with_other_features_is_named RC 3
  ARGS fam --train ${train} --test ${data}/three_features.csv OUT "three_features.csv: line 1, column 3: 4 columns, expected 3")
ftskill_cli_test(fam.missing_train_file_is_named RC nonzero
  ARGS fam --train ${data}/no_such.csv --test ${grid} OUT "--train")
ftskill_cli_test(fam.alpha_below_resolution_is_refused RC nonzero
  ARGS fam --train ${train} --test ${grid} --alpha 0 OUT "--alpha")
ftskill_cli_test(fam.vigilance_above_one_is_refused RC nonzero
  ARGS fam --train ${train} --test ${grid} --rho-a 1.5 OUT "--rho-a")
