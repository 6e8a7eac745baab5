# ports/linux/som: the host side of the self-organizing map (som_host.hpp): data files, scaling,
# map files (JSON, SOM_PAK .cod, the board image), training on the firmware's map, figures;
# the planar peg's contact states (planar_peg.hpp).
find_package(nlohmann_json 3 REQUIRED)
add_library(ftskill_som STATIC som_data.cpp som_maps.cpp som_train.cpp planar_peg.cpp)
target_include_directories(ftskill_som PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_som PUBLIC fw_som ftskill_host nlohmann_json::nlohmann_json PRIVATE ftskill_warnings)
