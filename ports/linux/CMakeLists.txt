# ports/linux: the `ftskill` host program. Each subcommand is one file commands/NAME.cpp that
# defines `void register_NAME(CLI::App& app)` (plus, when it needs libraries, commands/NAME.cmake);
# the list is generated from the folder, so a new subcommand lands without editing main.cpp.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Host-side building blocks of the program (clocks, console, contract handler, option helpers).
file(GLOB host_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
add_library(ftskill_host STATIC ${host_sources})
target_include_directories(ftskill_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(ftskill_host SYSTEM PUBLIC ${CLI11_INCLUDE_DIR})
target_link_libraries(ftskill_host PUBLIC platform fw_core nlohmann_json::nlohmann_json ftskill_warnings)

file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
set(command_list "")
foreach(src ${command_sources})
  get_filename_component(cmd ${src} NAME_WE)
  string(APPEND command_list "FTSKILL_COMMAND(${cmd})\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/commands.inc CONTENT "${command_list}")

add_library(ftskill_commands STATIC ${command_sources})
target_include_directories(ftskill_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ftskill_commands PUBLIC ftskill_host fw_app)
# Host-only libraries of the program, one folder each (sim, capture, ...): every sub-folder with a
# CMakeLists.txt. A subcommand that needs libraries says so in commands/NAME.cmake, e.g.
#   target_link_libraries(ftskill_commands PUBLIC fw_ft drv_netft)
ftskill_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB command_snippets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cmake)
foreach(snippet ${command_snippets})
  include(${snippet})
endforeach()

# The contract handler is part of the executable itself, so every library's references resolve to it.
add_executable(ftskill main.cpp contract_host.cpp)
target_include_directories(ftskill PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(ftskill PRIVATE FTSKILL_VERSION="${PROJECT_VERSION}")
target_link_libraries(ftskill PRIVATE ftskill_commands)
