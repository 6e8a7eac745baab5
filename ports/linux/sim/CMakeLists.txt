# ports/linux/sim: the simulated peg-in-hole cell (MuJoCo 2.2.2), its F/T front end and the
# simulated robot controller. Host only. Linked directly against libmujoco (its CMake config also
# needs libqhull-dev at generate time; ../shared/notes/sim-mujoco.md).
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY NAMES mujoco)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR "MuJoCo not found: install libmujoco-dev (cmake/install-deps.sh does)")
endif()

file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ftskill_sim STATIC ${sim_sources})
target_include_directories(ftskill_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(ftskill_sim SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_link_libraries(ftskill_sim PUBLIC ${MUJOCO_LIBRARY} platform fw_core fw_ft fw_proto PRIVATE ftskill_warnings)
