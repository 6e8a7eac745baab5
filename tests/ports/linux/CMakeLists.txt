# The `ftskill` program's command-line contract: options, exit codes, messages, JSON fields.

ftskill_cli_test(version_prints_the_project_version RC 0 ARGS --version OUT "ftskill ${PROJECT_VERSION}")
ftskill_cli_test(help_lists_the_run_subcommand RC 0 ARGS --help OUT "run +Run the firmware core")
ftskill_cli_test(no_subcommand_is_an_error RC nonzero ARGS OUT "subcommand is required")
ftskill_cli_test(unknown_option_is_named RC nonzero ARGS run --bogus OUT "--bogus")
ftskill_cli_test(run_bad_duration_names_the_option RC nonzero ARGS run --duration abc OUT "--duration")
ftskill_cli_test(run_bad_clock_names_the_option RC nonzero ARGS run --clock sundial OUT "--clock")
ftskill_cli_test(run_sim_reports_task_counters RC 0 ARGS run --duration 1 --quiet
  OUT "task safety runs=1000 overruns=0 skipped=0")
set(run_json ${CMAKE_CURRENT_BINARY_DIR}/run.json)
ftskill_cli_test(run_json_has_the_task_counters RC 0 ARGS run --duration 0.5 --quiet --json ${run_json}
  FILE ${run_json} FILE_MATCH "\"name\": \"heartbeat\"[^}]*\"runs\": 5")
ftskill_cli_test(run_json_unwritable_path_fails RC nonzero ARGS run --duration 0.01 --quiet --json /nonexistent/dir/x.json
  OUT "cannot write /nonexistent/dir/x.json")
ftskill_cli_test(run_realtime_keeps_the_periods RC 0 ARGS run --clock realtime --duration 0.3 --quiet
  OUT "task heartbeat runs=3 ")
