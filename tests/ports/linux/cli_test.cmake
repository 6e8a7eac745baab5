# ftskill_cli_test(GROUP NAME RC rc ARGS ... [SET -DVAR=value ...] [NEEDS fixture...] [MAKES fixture])
# One `ftskill` command-line test, cli.GROUP.NAME: runs ftskill with ARGS through cli_expect.cmake
# (the SET variables say what it must print and write) and expects the exit status RC. NEEDS
# takes the fixtures it requires (a list), MAKES the one it sets up.
set(FTSKILL_CLI_EXPECT ${CMAKE_CURRENT_LIST_DIR}/cli_expect.cmake)
function(ftskill_cli_test group name)
  cmake_parse_arguments(S "" "RC;MAKES" "ARGS;SET;NEEDS" ${ARGN})
  string(REPLACE ";" "|" args "$<TARGET_FILE:ftskill>;${S_ARGS}")
  add_test(NAME cli.${group}.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${args}" -DEXPECT_RC=${S_RC} ${S_SET} -P ${FTSKILL_CLI_EXPECT})
  if(S_NEEDS)
    set_tests_properties(cli.${group}.${name} PROPERTIES FIXTURES_REQUIRED "${S_NEEDS}")
  endif()
  if(S_MAKES)
    set_tests_properties(cli.${group}.${name} PROPERTIES FIXTURES_SETUP ${S_MAKES})
  endif()
endfunction()
