# `ftskill ft` command-line contract (docs/ft-pipeline.md): output columns, faults, errors naming
# line and column, exit codes. Same runner as tests/ports/linux (cli_expect.cmake).
set(ft_data ${CMAKE_CURRENT_SOURCE_DIR}/data)

ftskill_cli_test(ft.help_lists_the_options RC 0 ARGS ft --help OUT "--input.*--netft.*--config")
ftskill_cli_test(ft.needs_exactly_one_source RC 2 ARGS ft OUT "exactly one of --input FILE or --netft HOST")
set(counts_out ${CMAKE_CURRENT_BINARY_DIR}/counts_out.csv)
# Row 301 (t = 300 ms): 5 N on fz after the start-up tare: normalised 0.5 + 0.5 x 5/40 = 0.5625.
ftskill_cli_test(ft.counts_trace_is_calibrated_tared_and_normalised RC 0
  ARGS ft --input ${ft_data}/counts.csv --config ${ft_data}/counts.toml --output ${counts_out}
  OUT "400 samples, 200 valid, 1 faulted: force_limit=1"
  FILE ${counts_out}
  FILE_MATCH "^timestamp_us,fx,fy,fz,mx,my,mz,nfx,nfy,nfz,nmx,nmy,nmz,merit,valid,fault\n.*\n301000,0.000000,0.000000,5.000000,0.000000,0.000000,0.000000,0.500000,0.500000,0.562500,0.500000,0.500000,0.500000,5.000000,1,none\n.*390000,[^\n]*,0,force_limit\n")
set(wrench_json ${CMAKE_CURRENT_BINARY_DIR}/wrench.json)
ftskill_cli_test(ft.wrench_trace_reports_each_fault RC 0
  ARGS ft --input ${ft_data}/wrench.csv --config ${ft_data}/wrench.toml --json ${wrench_json}
  OUT "5000,2.000000,0.000000,-3.000000,0.100000,0.000000,0.000000,0.524994,0.500000,0.462494,0.524994,0.500000,0.500000,3.741657,1,none.*6000,[^\n]*,0,force_limit.*7000,[^\n]*,0,non_finite.*8000,[^\n]*,25.000000,0,torque_limit.*14000,[^\n]*,0,data_ready_timeout"
  FILE ${wrench_json} FILE_MATCH "\"force_limit\": 1,.*\"non_finite\": 1,.*\"valid\": 8")
ftskill_cli_test(ft.bad_count_names_line_and_column RC 3
  ARGS ft --input ${ft_data}/bad_count.csv --config ${ft_data}/counts.toml OUT "bad_count.csv:4:14: gauge count '5x'")
ftskill_cli_test(ft.unknown_config_key_names_line_and_column RC 3
  ARGS ft --input ${ft_data}/wrench.csv --config ${ft_data}/bad_key.toml OUT "bad_key.toml:3:1: unknown key 'tare.windw'")
ftskill_cli_test(ft.bad_config_value_names_line_and_column RC 3
  ARGS ft --input ${ft_data}/wrench.csv --config ${ft_data}/bad_value.toml OUT "bad_value.toml:2:11: limits.force_n: expected a number")
ftskill_cli_test(ft.rank_deficient_calibration_is_refused RC 3
  ARGS ft --input ${ft_data}/counts.csv --config ${ft_data}/rank.toml OUT "calibration: matrix rank below 6")
ftskill_cli_test(ft.counts_trace_without_calibration_is_refused RC 3
  ARGS ft --input ${ft_data}/counts.csv OUT "needs a \\[calibration\\]")
ftskill_cli_test(ft.missing_trace_fails RC 3 ARGS ft --input /nonexistent/t.csv OUT "/nonexistent/t.csv:0:0: cannot open")
ftskill_cli_test(ft.bad_rate_names_the_option RC nonzero ARGS ft --input ${ft_data}/wrench.csv --rate abc OUT "--rate")
ftskill_cli_test(ft.rate_beyond_three_times_the_cutoff_is_refused RC 3
  ARGS ft --input ${ft_data}/wrench.csv --rate 200 OUT "filter")
ftskill_cli_test(ft.unwritable_output_fails RC 4
  ARGS ft --input ${ft_data}/wrench.csv --config ${ft_data}/wrench.toml --output /nonexistent/dir/o.csv OUT "cannot write /nonexistent/dir/o.csv")
# No sensor at this port: three silences of 50 ms, then a clear error (bounded: about 0.2 s).
ftskill_cli_test(ft.silent_netft_fails_after_three_timeouts RC 4
  ARGS ft --netft 127.0.0.1 --netft-port 45999 --samples 5 --netft-timeout-ms 50 OUT "127.0.0.1:45999 silent for 3 x 50 ms")
