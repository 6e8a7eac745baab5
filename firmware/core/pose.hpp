// firmware/core/pose.hpp — the robot's pose as the board knows it: the tool centre point in the
// robot's base frame (micrometres) and the tool frame's orientation as Z-Y-X Euler angles
// (hundredths of a degree: yaw about base Z, then pitch, then roll), with the time the board
// assembled it. It arrives in the ROBOT_POSE frames (docs/can-protocol.md); a strategy that needs
// it (a compliance evaluator's depth, a skill's transition measured in the base frame) reads it
// from Strategy::on_pose(). Plain data, no cost.
#pragma once

#include <cstdint>

namespace ftskill {

struct RobotPose {
  std::int32_t x_um = 0, y_um = 0, z_um = 0;
  std::int16_t roll_cdeg = 0, pitch_cdeg = 0, yaw_cdeg = 0;
  std::uint64_t time_us = 0;  // when its last frame arrived (the board's clock)
};

}  // namespace ftskill
