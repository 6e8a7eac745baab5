# ports/linux/skill: the host side of seed 002's contact-formation skills (skill_host.hpp):
# demonstration logs, labelled samples and events files; classifier training; the event proposal;
# segments, directions and the merged graph; the skill file (JSON) and its board image.
find_package(nlohmann_json 3 REQUIRED)
add_library(ftskill_skill STATIC skill_files.cpp skill_learning.cpp)
target_include_directories(ftskill_skill PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_skill PUBLIC fw_secf ftskill_host nlohmann_json::nlohmann_json PRIVATE ftskill_warnings)
