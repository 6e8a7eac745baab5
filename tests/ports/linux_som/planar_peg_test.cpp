// The planar peg of seed 003 section 4 (ports/linux/som/planar_peg.hpp): every drawn configuration
// is one of its state, the wrench is the statics of its contact normals (checked by hand on poses
// worked out here), mirrors mirror, and a pose that puts the peg into the part is refused.
#include <cmath>
#include <random>

#include "som/planar_peg.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill::somhost;

namespace {

constexpr double kPi = 3.14159265358979323846;

PlanarPegGeometry quiet() {
  PlanarPegGeometry g;
  g.noise_n = 0;
  g.noise_nm = 0;
  return g;
}

}  // namespace

TEST_GROUP(PlanarPeg){};

TEST(PlanarPeg, EveryDrawnSampleIsAValidConfigurationOfItsStateWithinTheAngleLimit) {
  const PlanarPegGeometry g = quiet();
  std::mt19937_64 rng(3);
  for (int n = 1; n <= kPlanarStateCount; ++n) {
    for (bool mirrored : {false, true}) {
      const PlanarState st{n, mirrored};
      for (int i = 0; i < 200; ++i) {
        const PlanarSample s = sample_planar_state(st, g, rng);
        CHECK_TEXT(std::fabs(s.angle_deg) <= g.max_angle_deg + 1e-9, st.name().c_str());
        // The pose alone, with unit forces: still that state, and the wrench scales with the force.
        const PlanarCheck c = planar_wrench(st, g, s.x_mm, s.y_mm, s.angle_deg, {1.0, 1.0});
        CHECK_TEXT(c.valid, (st.name() + " sample " + std::to_string(i)).c_str());
      }
    }
  }
}

TEST(PlanarPeg, TheForceOfEachOnePointStateHasItsNormalsDirection) {
  const PlanarPegGeometry g = quiet();
  std::mt19937_64 rng(4);
  for (int i = 0; i < 200; ++i) {
    // p1: along the peg's own axis.
    PlanarSample s = sample_planar_state({1, false}, g, rng);
    DOUBLES_EQUAL(0.0, s.fx, 1e-9);
    CHECK(s.fz > 0);
    // p4 and p3: vertical in the world, so fx / fz = tan(theta) in the tilted tool frame.
    for (int n : {3, 4}) {
      s = sample_planar_state({n, false}, g, rng);
      DOUBLES_EQUAL(std::tan(s.angle_deg * kPi / 180), s.fx / s.fz, 1e-9);
    }
    // p2: across the hole (+X): fz / fx = -tan(theta).
    s = sample_planar_state({2, false}, g, rng);
    DOUBLES_EQUAL(-std::tan(s.angle_deg * kPi / 180), s.fz / s.fx, 1e-9);
    // p5: across the peg, pushing it to -x.
    s = sample_planar_state({5, false}, g, rng);
    DOUBLES_EQUAL(0.0, s.fz, 1e-9);
    CHECK(s.fx < 0);
  }
}

TEST(PlanarPeg, TheMomentIsTheContactForceTimesItsArmAboutTheSensor) {
  const PlanarPegGeometry g = quiet();  // peg 20 x 30 mm, hole 21 mm wide, 20 deep
  // p4 upright: the bottom-right corner (10 mm right of the axis, 30 mm below the sensor) on the top
  // surface 0.5 mm right of the hole's edge at 10.5 mm. A vertical 10 N: my = rz fx - rx fz
  // = (-0.030)(0) - (0.010)(10) = -0.1 N m.
  PlanarCheck c = planar_wrench({4, false}, g, 1.0, 0.0, 0.0, {10.0, 0.0});
  CHECK(c.valid);
  DOUBLES_EQUAL(0.0, c.wrench.fx, 1e-12);
  DOUBLES_EQUAL(10.0, c.wrench.fz, 1e-12);
  DOUBLES_EQUAL(-0.1, c.wrench.my, 1e-12);
  // p2 upright at depth 5 mm: the bottom-left corner on the left wall (x = -10.5) pushed +X by 4 N:
  // my = rz fx - rx fz = (-0.030)(4) = -0.12 N m.
  c = planar_wrench({2, false}, g, -0.5, -5.0, 0.0, {4.0, 0.0});
  CHECK(c.valid);
  DOUBLES_EQUAL(4.0, c.wrench.fx, 1e-12);
  DOUBLES_EQUAL(-0.12, c.wrench.my, 1e-12);
  // p6 wedged: its two normals add; 2b cos + d sin = 2a at d = 10 mm gives theta, both forces 5 N.
  const double r = std::hypot(21.0, 10.0), phi = std::atan2(10.0, 21.0);
  const double theta = phi - std::acos(20.0 / r);
  const double px = -10.5 + 10.0 * std::cos(theta), py = -10.0 + 10.0 * std::sin(theta);
  c = planar_wrench({6, false}, g, px, py, theta * 180 / kPi, {5.0, 5.0});
  CHECK(c.valid);
  // Corner force +X: fx 5 cos, fz -5 sin; side force -e_x: fx -5.
  DOUBLES_EQUAL(5.0 * std::cos(theta) - 5.0, c.wrench.fx, 1e-9);
  DOUBLES_EQUAL(-5.0 * std::sin(theta), c.wrench.fz, 1e-9);
}

TEST(PlanarPeg, APrimedStateIsTheMirrorImage) {
  const PlanarPegGeometry g = quiet();
  std::mt19937_64 rng(5);
  for (int n = 1; n <= kPlanarStateCount; ++n) {
    for (int i = 0; i < 50; ++i) {
      const PlanarSample s = sample_planar_state({n, false}, g, rng);
      const PlanarCheck c = planar_wrench({n, false}, g, s.x_mm, s.y_mm, s.angle_deg, {3.0, 7.0});
      const PlanarCheck m = planar_wrench({n, true}, g, -s.x_mm, s.y_mm, -s.angle_deg, {3.0, 7.0});
      CHECK(c.valid && m.valid);
      DOUBLES_EQUAL(-c.wrench.fx, m.wrench.fx, 1e-12);
      DOUBLES_EQUAL(c.wrench.fz, m.wrench.fz, 1e-12);
      DOUBLES_EQUAL(-c.wrench.my, m.wrench.my, 1e-12);
      // The unprimed state is not found at the mirrored pose (except the symmetric upright ones).
      if (std::fabs(s.angle_deg) > 0.5 && n != 6) CHECK(!planar_wrench({n, false}, g, -s.x_mm, s.y_mm, -s.angle_deg, {1, 1}).valid);
    }
  }
}

TEST(PlanarPeg, APoseThatPutsThePegIntoThePartIsRefused) {
  const PlanarPegGeometry g = quiet();
  // p1 with the bottom face on the left edge but tilted left-down: its left corner is in the top surface.
  CHECK(!planar_wrench({1, false}, g, -10.5 + 5.0 * std::cos(0.1), 5.0 * std::sin(0.1), 0.1 * 180 / kPi, {1, 1}).valid);
  // p4 upright but 2 mm into the surface.
  CHECK(!planar_wrench({4, false}, g, 1.0, -2.0, 0.0, {1, 1}).valid);
  // p2 at depth 5 mm, tilted 10 degrees right-down: the peg's right side cuts the right wall.
  const double t = -10.0 * kPi / 180;
  CHECK(!planar_wrench({2, false}, g, -10.5 + 10 * std::cos(t), -5 + 10 * std::sin(t), -10.0, {1, 1}).valid);
  // Beyond the angle limit.
  PlanarPegGeometry small = g;
  small.max_angle_deg = 1.0;
  CHECK(!planar_wrench({4, false}, small, 1.0 + 10 * (1 - std::cos(0.05)), 10 * std::sin(0.05), 0.05 * 180 / kPi, {1, 1}).valid);
}

TEST(PlanarPeg, TheSamplesAreTheSameForTheSameSeed) {
  const PlanarPegGeometry g;  // with noise
  std::mt19937_64 a(11), b(11);
  for (int n = 1; n <= kPlanarStateCount; ++n) {
    const PlanarSample x = sample_planar_state({n, true}, g, a), y = sample_planar_state({n, true}, g, b);
    DOUBLES_EQUAL(x.fx, y.fx, 0);
    DOUBLES_EQUAL(x.my, y.my, 0);
  }
}

TEST(PlanarPeg, StateNamesParse) {
  CHECK(parse_planar_state("p1").has_value());
  CHECK(parse_planar_state("p6'")->mirrored);
  LONGS_EQUAL(4, parse_planar_state("p4'")->number);
  CHECK(!parse_planar_state("p7").has_value());
  CHECK(!parse_planar_state("p0").has_value());
  CHECK(!parse_planar_state("p1x").has_value());
  CHECK(!parse_planar_state("q1").has_value());
  STRCMP_EQUAL("p3'", (PlanarState{3, true}).name().c_str());
}
