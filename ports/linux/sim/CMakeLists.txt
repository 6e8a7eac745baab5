# ports/linux/sim: the simulated peg-in-hole cell (MuJoCo 2.2.2), its F/T front end, the simulated
# robot controller and the experiment harness of `ftskill sim`. Host only. Linked directly against
# libmujoco (its CMake config also needs libqhull-dev at generate time; docs/platform-facts.md, "The MuJoCo package").
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY NAMES mujoco)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR "MuJoCo not found: install libmujoco-dev (cmake/install-deps.sh does)")
endif()

# The cell, the sensor and the robot: no firmware core inside.
add_library(ftskill_sim STATIC
  scene.cpp box_collision.cpp cylinder_collision.cpp hole_collision.cpp cell.cpp rule_controller.cpp sim_ft_front_end.cpp robot_controller.cpp
  descent.cpp)
target_include_directories(ftskill_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(ftskill_sim SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_link_libraries(ftskill_sim PUBLIC ${MUJOCO_LIBRARY} platform fw_core fw_ft fw_proto PRIVATE ftskill_warnings)

# The cell with the firmware core (firmware/app Application) in the loop, built in or as a lockstep
# board (ports/lockstep_board: the host build in process, or the QEMU image), and its session recorder.
add_library(ftskill_sim_experiment STATIC experiment.cpp lockstep_host.cpp session.cpp)
target_link_libraries(ftskill_sim_experiment PUBLIC ftskill_sim ftskill_canio ftskill_board fw_app port_lockstep_board drv_can_sim drv_lockstep drv_slcan ftskill_host
                      PRIVATE ftskill_warnings)
