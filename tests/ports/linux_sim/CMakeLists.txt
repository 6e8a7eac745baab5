# Tests of the simulated cell (ports/linux/sim): scene validation, the replacement narrow phase,
# contact signs, the naive rule controller on the seed's offsets, the simulated F/T front end.
ftskill_add_cpputest(test_linux_sim
  SOURCES scene_test.cpp box_collision_test.cpp cell_test.cpp sensor_test.cpp robot_controller_test.cpp
  LINK ftskill_sim fw_ft fw_proto drv_can_sim ftskill_host)
# The host benchmark lives in tests/bench/sim (tests/CMakeLists.txt does not walk tests/bench).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/sim ${CMAKE_BINARY_DIR}/tests/bench/sim)
