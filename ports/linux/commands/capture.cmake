# `ftskill capture` needs the capture library (ports/linux/capture) and, for --dbc's default, the
# source tree's docs/ftskill.dbc.
target_link_libraries(ftskill_commands PUBLIC ftskill_capture)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/capture.cpp PROPERTIES
  COMPILE_DEFINITIONS "FTSKILL_DEFAULT_DBC=\"${PROJECT_SOURCE_DIR}/docs/ftskill.dbc\"")
