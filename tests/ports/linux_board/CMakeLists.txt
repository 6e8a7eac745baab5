# The robot's side of an image transfer (ports/linux/board) against the board's engine
# (firmware/transfer) in-process, over a link that loses, reorders, duplicates or alters frames.
ftskill_add_cpputest(test_board SOURCES transfer_client_test.cpp can_transfer_port_test.cpp identity_test.cpp
  LINK ftskill_board fw_transfer drv_can_sim)

# A stand-in board on an SLCAN pty (the engine over a RAM store) and the `ftskill board` command
# driven against it end to end: push, pull, list, config get|set|load, refusals, a timeout.
add_executable(board_responder board_responder.cpp ${PROJECT_SOURCE_DIR}/ports/linux/contract_host.cpp)
target_include_directories(board_responder PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(board_responder PRIVATE ftskill_canio fw_transfer fw_config fw_kb fw_nnc ftskill_warnings)
foreach(scenario push_pull_list config refusals timeout real_board)
  add_test(NAME cli.board.${scenario}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/board_cli_test.sh ${scenario} $<TARGET_FILE:ftskill>
            $<TARGET_FILE:board_responder> $<TARGET_FILE:slcan_bridge> ${CMAKE_CURRENT_BINARY_DIR}/work_${scenario})
  set_tests_properties(cli.board.${scenario} PROPERTIES TIMEOUT 60)
endforeach()

# What is checked before the bus is opened (no board needed).
ftskill_cli_test(board.help_lists_the_subcommands RC 0 ARGS board --help OUT "push.*pull.*list.*config.*info")
ftskill_cli_test(board.config_set_help_names_its_options RC 0 ARGS board config set --help OUT "NAME=VALUE.*--can.*--node")
ftskill_cli_test(board.a_value_out_of_range_names_the_field_and_its_range RC 3
  ARGS board config set --can slcan:/nonexistent limits.force_n=99999
  OUT "limits.force_n=99999 refused: limits.force_n must be 0.1 .. 5000 N")
ftskill_cli_test(board.an_unknown_field_is_a_usage_error RC 2
  ARGS board config set --can slcan:/nonexistent limits.forse_n=1 OUT "no field named limits.forse_n")
ftskill_cli_test(board.set_without_an_equals_sign_is_a_usage_error RC 2
  ARGS board config set --can slcan:/nonexistent limits.force_n OUT "expected NAME=VALUE")
ftskill_cli_test(board.an_unknown_kind_lists_the_kinds RC 2
  ARGS board pull --can slcan:/nonexistent --kind maps --out x OUT "kb \\(1\\), kb-network \\(2\\), config \\(3\\)")
ftskill_cli_test(board.the_sim_bus_is_refused RC 2 ARGS board list --can sim OUT "no board on it")
ftskill_cli_test(board.a_node_out_of_range_is_refused RC 2 ARGS board list --can slcan:/nonexistent --node 16
  OUT "--node must be 1..15")
ftskill_cli_test(board.a_node_that_wraps_a_byte_is_refused RC 2 ARGS board list --can slcan:/nonexistent --node 257
  OUT "--node must be 1..15, not 257")
ftskill_cli_test(board.a_missing_device_is_an_io_error RC 4 ARGS board list --can slcan:/nonexistent/tty
  OUT "cannot open")
ftskill_cli_test(board.a_file_that_is_not_a_knowledge_base_is_not_pushed RC 3
  ARGS board push --can slcan:/nonexistent --kind kb ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
  OUT "not a knowledge-base image")

# One bus for two SLCAN programs: the real board core (`ftskill run --can slcan:A`) and the tool.
add_executable(slcan_bridge slcan_bridge.cpp ${PROJECT_SOURCE_DIR}/ports/linux/contract_host.cpp)
target_link_libraries(slcan_bridge PRIVATE ftskill_canio ftskill_warnings)
