// firmware/ft/frames.hpp — tool-load (gravity) compensation in the sensor frame, and the move of
// the wrench from the sensor frame to the tool point.
//
// ToolLoad: a tool of mass m with its centre of mass c (sensor frame, m) loads the sensor with
//   f_load = m g ĝ,   m_load = c x f_load
// where ĝ is the unit gravity direction in the sensor frame. ĝ is either fixed (configuration;
// a sensor that never tilts) or set from outside with set_gravity_direction() whenever the robot
// reports its tool orientation (ROBOT_TOOL_ORIENTATION; that frame gives the direction in the tool
// frame, equal to the sensor frame only while the tool frame is not rotated: docs/conventions.md,
// "Tool orientation"). compensate() subtracts the load.
//
// ToolFrame: the tool frame T has its origin at p and its axes as the columns of R, both in the
// sensor frame S. The wrench adjoint moves (f, m) measured at S to the tool point, in tool axes:
//   f_T = R^T f_S,   m_T = R^T (m_S - p x f_S)
// configure() refuses an R that is not a rotation (|R^T R - I| > 1e-4 or det R < 0) and any
// non-finite entry.
// Cost: compensate() 6 subtractions; apply() two 3x3 products and a cross product (~45 flops).
#pragma once

#include <Eigen/Geometry>

#include "ft/ft_types.hpp"
#include "platform/status.hpp"

namespace ftskill::ft {

constexpr float kStandardGravity = 9.80665f;  // m/s^2

struct ToolLoadConfig {
  float mass_kg = 0.0f;                  // >= 0; 0 disables the compensation
  float com_m[3] = {0.0f, 0.0f, 0.0f};   // centre of mass in the sensor frame
  float gravity_dir[3] = {0.0f, 0.0f, -1.0f};  // initial / fixed direction, sensor frame, any length > 0
  bool gravity_from_robot = false;       // true: set_gravity_direction() updates it; false: fixed
};

class ToolLoad {
 public:
  // kInvalidArgument for a negative or non-finite mass, a non-finite CoM or a zero direction.
  [[nodiscard]] Status configure(const ToolLoadConfig& config);
  // New gravity direction in the sensor frame (normalised here). kInvalidArgument for a zero
  // or non-finite vector; kRefused when the configuration says the direction is fixed. O(1).
  [[nodiscard]] Status set_gravity_direction(float x, float y, float z);
  // The same from the sensor's orientation in a world frame whose z points up: the unit
  // quaternion (w, x, y, z) rotating sensor coordinates into world coordinates (normalised here).
  // Gravity in the sensor frame is then R^T (0, 0, -1). kInvalidArgument for a zero or non-finite
  // quaternion; kRefused when the direction is fixed. O(1).
  [[nodiscard]] Status set_sensor_orientation(float qw, float qx, float qy, float qz);
  const Vec3& gravity_direction() const { return gravity_; }
  // The tool's own load as the sensor sees it now.
  const Vec6& load() const { return load_; }
  Vec6 compensate(const Vec6& w) const { return w - load_; }

 private:
  void update_load();
  float mass_kg_ = 0.0f;
  Vec3 com_ = Vec3::Zero();
  Vec3 gravity_ = Vec3(0.0f, 0.0f, -1.0f);
  bool from_robot_ = false;
  Vec6 load_ = Vec6::Zero();
};

struct ToolFrameConfig {
  // Columns: the tool's x, y, z axes in sensor coordinates (R_sensor_tool). Identity by default.
  float rotation[3][3] = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
  float origin_m[3] = {0.0f, 0.0f, 0.0f};  // tool point in the sensor frame
};

class ToolFrame {
 public:
  [[nodiscard]] Status configure(const ToolFrameConfig& config);
  Vec6 apply(const Vec6& w) const {
    const Vec3 f = w.head<3>();
    const Vec3 m = w.tail<3>();
    Vec6 out;
    out.head<3>() = rt_ * f;
    out.tail<3>() = rt_ * (m - origin_.cross(f));
    return out;
  }

 private:
  Mat3 rt_ = Mat3::Identity();  // R^T
  Vec3 origin_ = Vec3::Zero();
};

}  // namespace ftskill::ft
