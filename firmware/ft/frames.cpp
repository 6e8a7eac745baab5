#include "ft/frames.hpp"

#include <cmath>

#include <Eigen/LU>  // determinant()


namespace ftskill::ft {

namespace {
bool finite3(const float* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
}  // namespace

Status ToolLoad::configure(const ToolLoadConfig& config) {
  if (!std::isfinite(config.mass_kg) || config.mass_kg < 0.0f) return Status::kInvalidArgument;
  if (!finite3(config.com_m) || !finite3(config.gravity_dir)) return Status::kInvalidArgument;
  const Vec3 g(config.gravity_dir[0], config.gravity_dir[1], config.gravity_dir[2]);
  const float n = g.norm();
  if (!(n > 1e-6f) || !std::isfinite(n)) return Status::kInvalidArgument;
  mass_kg_ = config.mass_kg;
  com_ = Vec3(config.com_m[0], config.com_m[1], config.com_m[2]);
  gravity_ = g / n;
  from_robot_ = config.gravity_from_robot;
  update_load();
  return Status::kOk;
}

Status ToolLoad::set_gravity_direction(float x, float y, float z) {
  if (!from_robot_) return Status::kRefused;
  const Vec3 g(x, y, z);
  const float n = g.norm();
  if (!std::isfinite(n) || !(n > 1e-6f)) return Status::kInvalidArgument;
  gravity_ = g / n;
  update_load();
  return Status::kOk;
}

Status ToolLoad::set_sensor_orientation(float qw, float qx, float qy, float qz) {
  if (!from_robot_) return Status::kRefused;
  const float n2 = qw * qw + qx * qx + qy * qy + qz * qz;
  if (!std::isfinite(n2) || !(n2 > 1e-12f)) return Status::kInvalidArgument;
  const float s = 2.0f / n2;  // unnormalised quaternion: R = I + s (...) stays a rotation
  // R^T e_z is the third row of R; gravity is minus that.
  const float gx = -(s * (qx * qz - qw * qy));
  const float gy = -(s * (qy * qz + qw * qx));
  const float gz = -(1.0f - s * (qx * qx + qy * qy));
  return set_gravity_direction(gx, gy, gz);
}

void ToolLoad::update_load() {
  const Vec3 f = (mass_kg_ * kStandardGravity) * gravity_;
  load_.head<3>() = f;
  load_.tail<3>() = com_.cross(f);
}

Status ToolFrame::configure(const ToolFrameConfig& config) {
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    if (!finite3(config.rotation[i])) return Status::kInvalidArgument;
    for (int j = 0; j < 3; ++j) r(i, j) = config.rotation[i][j];
  }
  if (!finite3(config.origin_m)) return Status::kInvalidArgument;
  const float orth_error = (r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(orth_error <= 1e-4f) || r.determinant() < 0.0f) return Status::kInvalidArgument;
  rt_ = r.transpose();
  origin_ = Vec3(config.origin_m[0], config.origin_m[1], config.origin_m[2]);
  return Status::kOk;
}

}  // namespace ftskill::ft
