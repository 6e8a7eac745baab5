// firmware/ft tool frame (wrench adjoint) against hand-computed cases, and tool-load compensation
// under rotations of the sensor.
#include <cmath>

#include <Eigen/Geometry>

#include "ft/frames.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft;

namespace {
Vec6 wrench(float fx, float fy, float fz, float mx, float my, float mz) {
  Vec6 w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}
void check_vec6(const Vec6& expected, const Vec6& actual, double tol) {
  for (int i = 0; i < 6; ++i) DOUBLES_EQUAL(expected(i), actual(i), tol);
}
}  // namespace

TEST_GROUP(ToolFrame) {};

TEST(ToolFrame, IdentityLeavesTheWrench) {
  ToolFrame t;
  CHECK_TRUE(ok(t.configure(ToolFrameConfig{})));
  const Vec6 w = wrench(1, 2, 3, 0.1f, 0.2f, 0.3f);
  check_vec6(w, t.apply(w), 1e-7);
}

TEST(ToolFrame, OffsetAddsTheLeverArmMoment) {
  // Tool point 0.1 m along sensor z; a force of 10 N along x acting at the sensor origin has, about
  // the tool point, m = (o - p) x f = (0,0,-0.1) x (10,0,0) = (0, -1, 0) N·m.
  ToolFrameConfig cfg;
  cfg.origin_m[2] = 0.1f;
  ToolFrame t;
  CHECK_TRUE(ok(t.configure(cfg)));
  check_vec6(wrench(10, 0, 0, 0, -1, 0), t.apply(wrench(10, 0, 0, 0, 0, 0)), 1e-6);
  // A pure moment does not change with the point.
  check_vec6(wrench(0, 0, 0, 0.5f, 0, 0), t.apply(wrench(0, 0, 0, 0.5f, 0, 0)), 1e-7);
}

TEST(ToolFrame, RotationAboutZExpressesTheWrenchInToolAxes) {
  // Tool axes = sensor axes turned +90 deg about z: tool x = sensor y, tool y = -sensor x.
  ToolFrameConfig cfg;
  const float r[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};  // columns are the tool axes
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cfg.rotation[i][j] = r[i][j];
  ToolFrame t;
  CHECK_TRUE(ok(t.configure(cfg)));
  // Force along sensor y is along tool x; moment about sensor x is about tool -y.
  check_vec6(wrench(5, 0, 0, 0, -0.2f, 0), t.apply(wrench(0, 5, 0, 0.2f, 0, 0)), 1e-6);
}

TEST(ToolFrame, RotationAndOffsetTogether) {
  // R = +90 deg about x (tool y = sensor z, tool z = -sensor y), p = (0.05, 0, 0).
  // f_S = (0, 0, 10): m about p = -p x f = -(0.05,0,0) x (0,0,10) = -(0*10-0*0, 0*0-0.05*10, 0) = (0, 0.5, 0).
  // In tool axes: f_T = R^T f_S = (0, 10, 0); m_T = R^T (0, 0.5, 0) = (0, 0, -0.5).
  ToolFrameConfig cfg;
  const float r[3][3] = {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cfg.rotation[i][j] = r[i][j];
  cfg.origin_m[0] = 0.05f;
  ToolFrame t;
  CHECK_TRUE(ok(t.configure(cfg)));
  check_vec6(wrench(0, 10, 0, 0, 0, -0.5f), t.apply(wrench(0, 0, 10, 0, 0, 0)), 1e-6);
}

TEST(ToolFrame, RefusesANonRotation) {
  ToolFrameConfig scaled;
  scaled.rotation[0][0] = 2.0f;
  ToolFrame t;
  CHECK_TRUE(t.configure(scaled) == Status::kInvalidArgument);
  ToolFrameConfig mirror;
  mirror.rotation[2][2] = -1.0f;
  CHECK_TRUE(t.configure(mirror) == Status::kInvalidArgument);
  ToolFrameConfig nan;
  nan.origin_m[1] = NAN;
  CHECK_TRUE(t.configure(nan) == Status::kInvalidArgument);
}

TEST_GROUP(ToolLoad) {};

TEST(ToolLoad, FixedGravityLoadOfAnOffsetMass) {
  ToolLoadConfig cfg;
  cfg.mass_kg = 0.5f;
  cfg.com_m[0] = 0.02f;
  ToolLoad load;
  CHECK_TRUE(ok(load.configure(cfg)));
  // f = 0.5 x 9.80665 x (0,0,-1); m = c x f = (0.02,0,0) x (0,0,-4.903) = (0, 0.0981, 0).
  const Vec6 l = load.load();
  DOUBLES_EQUAL(-4.903325, l(2), 1e-5);
  DOUBLES_EQUAL(0.0980665, l(4), 1e-6);
  DOUBLES_EQUAL(0.0, l(3), 1e-7);
  CHECK_TRUE(load.set_gravity_direction(1, 0, 0) == Status::kRefused);
}

TEST(ToolLoad, CompensationCancelsTheToolUnderAnyOrientation) {
  ToolLoadConfig cfg;
  cfg.mass_kg = 1.2f;
  cfg.com_m[0] = 0.01f;
  cfg.com_m[1] = -0.005f;
  cfg.com_m[2] = 0.08f;
  cfg.gravity_from_robot = true;
  ToolLoad load;
  CHECK_TRUE(ok(load.configure(cfg)));
  const Eigen::Vector3f c(cfg.com_m[0], cfg.com_m[1], cfg.com_m[2]);
  const Eigen::Vector3f g_world(0, 0, -kStandardGravity);
  const float angles[][3] = {{0, 0, 0}, {0.3f, 0, 0}, {0, -1.1f, 0.4f}, {3.0f, 0.2f, -2.0f}, {1.5708f, 0, 0}};
  for (const auto& a : angles) {
    // Sensor orientation in the world; gravity as the sensor sees it: R^T g.
    const Eigen::Matrix3f r = (Eigen::AngleAxisf(a[2], Eigen::Vector3f::UnitZ()) *
                               Eigen::AngleAxisf(a[1], Eigen::Vector3f::UnitY()) *
                               Eigen::AngleAxisf(a[0], Eigen::Vector3f::UnitX())).toRotationMatrix();
    const Eigen::Vector3f g_s = r.transpose() * g_world;
    // What the sensor reads from the hanging tool alone: the reaction-free load of the mass.
    Vec6 measured;
    measured.head<3>() = cfg.mass_kg * g_s;
    measured.tail<3>() = c.cross(Eigen::Vector3f(cfg.mass_kg * g_s));
    // The robot reports the direction scaled arbitrarily; the module normalises it.
    CHECK_TRUE(ok(load.set_gravity_direction(3 * g_s(0), 3 * g_s(1), 3 * g_s(2))));
    const Vec6 rest = load.compensate(measured);
    for (int i = 0; i < 6; ++i) DOUBLES_EQUAL(0.0, rest(i), 1e-5);
  }
  CHECK_TRUE(load.set_gravity_direction(0, 0, 0) == Status::kInvalidArgument);
  CHECK_TRUE(load.set_gravity_direction(NAN, 0, 1) == Status::kInvalidArgument);
}

TEST(ToolLoad, SensorOrientationQuaternionGivesGravityInTheSensorFrame) {
  ToolLoadConfig cfg;
  cfg.mass_kg = 1.0f;
  cfg.gravity_from_robot = true;
  ToolLoad load;
  CHECK_TRUE(ok(load.configure(cfg)));
  const Eigen::Quaternionf qs[] = {Eigen::Quaternionf::Identity(),
                                   Eigen::Quaternionf(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized())),
                                   Eigen::Quaternionf(Eigen::AngleAxisf(3.0f, Eigen::Vector3f::UnitX()))};
  for (const Eigen::Quaternionf& q : qs) {
    // Oracle: Eigen's rotation matrix of the quaternion.
    const Eigen::Vector3f expected = q.toRotationMatrix().transpose() * Eigen::Vector3f(0, 0, -1);
    // Scaled by 2: the module must normalise.
    CHECK_TRUE(ok(load.set_sensor_orientation(2 * q.w(), 2 * q.x(), 2 * q.y(), 2 * q.z())));
    for (int i = 0; i < 3; ++i) DOUBLES_EQUAL(expected(i), load.gravity_direction()(i), 1e-5);
  }
  CHECK_TRUE(load.set_sensor_orientation(0, 0, 0, 0) == Status::kInvalidArgument);
}

TEST(ToolLoad, RefusesNegativeMassAndZeroDirection) {
  ToolLoadConfig neg;
  neg.mass_kg = -1.0f;
  ToolLoad load;
  CHECK_TRUE(load.configure(neg) == Status::kInvalidArgument);
  ToolLoadConfig zero;
  zero.gravity_dir[2] = 0.0f;
  CHECK_TRUE(load.configure(zero) == Status::kInvalidArgument);
}
