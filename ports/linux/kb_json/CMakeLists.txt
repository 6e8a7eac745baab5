# ports/linux/kb_json: the knowledge base as JSON (kb_json.hpp), read and written the same way by
# `ftskill kb` and `ftskill sim`.
find_package(nlohmann_json 3 REQUIRED)
add_library(ftskill_kb_json STATIC kb_json.cpp)
target_include_directories(ftskill_kb_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_kb_json PUBLIC fw_kb ftskill_host nlohmann_json::nlohmann_json PRIVATE ftskill_warnings)
