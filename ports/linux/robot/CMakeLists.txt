# ports/linux/robot: the robot controller's end of the CAN protocol (RobotLink), for the demo
# capture and tests. Host only: the board is the other end (firmware/proto BoardLink).
add_library(ftskill_robot STATIC robot_link.cpp)
target_include_directories(ftskill_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_robot PUBLIC fw_proto PRIVATE ftskill_warnings)
