// The cylinder-box narrow phase against analytic cases: a cap on a face gives its clipped rim,
// a side on a face a line (two points), a tilted rim one point; contacts lie in both shapes at
// the overlap depth, normals point from the cylinder (geom 1) to the box, separation gives none.
#include <cmath>

#include "sim/cylinder_collision.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill::sim;

namespace {
const mjtNum kIdentity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
const mjtNum kSlabCentre[3] = {0, 0, 0}, kSlabHalf[3] = {5, 5, 1};  // top face at z = 1

// Rotation about y by angle a (row-major); its third column is the cylinder's axis.
void rot_y(double a, mjtNum r[9]) {
  const double c = std::cos(a), s = std::sin(a);
  const mjtNum m[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  for (int i = 0; i < 9; ++i) r[i] = m[i];
}

// Distance of p from the cylinder's axis line through c along a, and its axial coordinate.
void cylinder_coords(const mjtNum p[3], const mjtNum c[3], const mjtNum r[9], double& radial, double& axial) {
  const double a[3] = {r[2], r[5], r[8]};
  const double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  axial = d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
  const double e[3] = {d[0] - axial * a[0], d[1] - axial * a[1], d[2] - axial * a[2]};
  radial = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

void check_frame_orthonormal(const mjContact& c) {
  const mjtNum* f = c.frame;
  for (int i = 0; i < 3; ++i) {
    DOUBLES_EQUAL(1.0, f[3 * i] * f[3 * i] + f[3 * i + 1] * f[3 * i + 1] + f[3 * i + 2] * f[3 * i + 2], 1e-12);
    const int j = (i + 1) % 3;
    DOUBLES_EQUAL(0.0, f[3 * i] * f[3 * j] + f[3 * i + 1] * f[3 * j + 1] + f[3 * i + 2] * f[3 * j + 2], 1e-12);
  }
}
}  // namespace

TEST_GROUP(CylinderCollision){};

TEST(CylinderCollision, SeparatedAboveTheFaceGivesNoContact) {
  const mjtNum pc[3] = {0.2, 0.1, 2.001};  // bottom cap 1 mm above the slab's top face
  mjContact con[kCylinderBoxMaxContacts];
  CHECK_EQUAL(0, collide_cylinder_and_box(pc, kIdentity, 0.5, 1.0, kSlabCentre, kIdentity, kSlabHalf, 0.0, con,
                                          kCylinderBoxMaxContacts));
}

TEST(CylinderCollision, SeparatedDiagonallyFromAnEdgeGivesNoContact) {
  // The box's vertical edge at (1, 1) is 0.566 from the axis, the radius 0.5: only the direction
  // from the axis to the edge separates them (both face axes overlap).
  const mjtNum pb[3] = {0, 0, 0}, hb[3] = {1, 1, 1};
  const mjtNum pc[3] = {1.4, 1.4, 0};
  mjContact con[kCylinderBoxMaxContacts];
  CHECK_EQUAL(0, collide_cylinder_and_box(pc, kIdentity, 0.5, 1.0, pb, kIdentity, hb, 0.0, con, kCylinderBoxMaxContacts));
}

TEST(CylinderCollision, CapRestingOnAFaceGivesItsRimAtTheOverlapDepth) {
  const mjtNum pc[3] = {0.3, -0.2, 1.9};  // bottom cap at z = 0.9: 0.1 deep
  mjContact con[kCylinderBoxMaxContacts];
  const int n = collide_cylinder_and_box(pc, kIdentity, 0.5, 1.0, kSlabCentre, kIdentity, kSlabHalf, 0.0, con,
                                         kCylinderBoxMaxContacts);
  CHECK_EQUAL(8, n);  // the rim sampled every 45 degrees, all over the face
  for (int i = 0; i < n; ++i) {
    DOUBLES_EQUAL(-0.1, con[i].dist, 1e-12);
    DOUBLES_EQUAL(-1.0, con[i].frame[2], 1e-12);  // from the cylinder (above) to the box
    DOUBLES_EQUAL(0.95, con[i].pos[2], 1e-12);    // midway between the surfaces
    double radial, axial;
    cylinder_coords(con[i].pos, pc, kIdentity, radial, axial);
    DOUBLES_EQUAL(0.5, radial, 1e-12);
    check_frame_orthonormal(con[i]);
  }
}

TEST(CylinderCollision, CapOverhangingTheFaceEdgeIsClippedToTheFace) {
  // Slab edge at x = 1 under a cap centred at x = 1.1: three rim samples and the two crossings.
  const mjtNum hb[3] = {1, 1, 1};
  const mjtNum pc[3] = {1.1, 0, 1.9};
  mjContact con[kCylinderBoxMaxContacts];
  const int n = collide_cylinder_and_box(pc, kIdentity, 0.5, 1.0, kSlabCentre, kIdentity, hb, 0.0, con,
                                         kCylinderBoxMaxContacts);
  CHECK_EQUAL(5, n);
  int on_edge = 0;
  for (int i = 0; i < n; ++i) {
    CHECK(con[i].pos[0] <= 1.0 + 1e-12);  // inside the box's face: no ghost beyond the edge
    double radial, axial;
    cylinder_coords(con[i].pos, pc, kIdentity, radial, axial);
    CHECK(radial <= 0.5 + 1e-12);  // and inside the cylinder
    DOUBLES_EQUAL(-0.1, con[i].dist, 1e-12);
    if (std::fabs(con[i].pos[0] - 1.0) < 1e-12) ++on_edge;
  }
  CHECK_EQUAL(2, on_edge);
}

TEST(CylinderCollision, SideLyingOnAFaceGivesTwoPointsAtTheEndsOfTheLine) {
  mjtNum rc[9];
  rot_y(0.5 * 3.14159265358979323846, rc);  // axis along x
  const mjtNum pc[3] = {0.4, 0.3, 1.45};        // lowest line at z = 0.95: 0.05 deep
  mjContact con[kCylinderBoxMaxContacts];
  const int n = collide_cylinder_and_box(pc, rc, 0.5, 1.0, kSlabCentre, kIdentity, kSlabHalf, 0.0, con,
                                         kCylinderBoxMaxContacts);
  CHECK_EQUAL(2, n);
  DOUBLES_EQUAL(2.0, std::fabs(con[0].pos[0] - con[1].pos[0]), 1e-9);  // both ends of the 2-long side
  for (int i = 0; i < n; ++i) {
    DOUBLES_EQUAL(-0.05, con[i].dist, 1e-9);
    DOUBLES_EQUAL(-1.0, con[i].frame[2], 1e-12);
    DOUBLES_EQUAL(0.3, con[i].pos[1], 1e-9);
    DOUBLES_EQUAL(0.975, con[i].pos[2], 1e-9);
    DOUBLES_EQUAL(1.0, std::fabs(con[i].pos[0] - 0.4), 1e-9);
  }
}

TEST(CylinderCollision, TiltedCylinderTouchesWithItsRimAtOnePoint) {
  const double tilt = 30.0 * 3.14159265358979323846 / 180.0, s = std::sin(tilt), c = std::cos(tilt);
  mjtNum rc[9];
  rot_y(tilt, rc);
  const double r = 0.5, h = 1.0, depth = 0.01;
  const mjtNum pc[3] = {0.2, 0.1, 1.0 - depth + h * c + r * s};  // the rim's lowest point 0.01 deep
  mjContact con[kCylinderBoxMaxContacts];
  const int n = collide_cylinder_and_box(pc, rc, r, h, kSlabCentre, kIdentity, kSlabHalf, 0.0, con,
                                         kCylinderBoxMaxContacts);
  CHECK_EQUAL(1, n);
  DOUBLES_EQUAL(-depth, con[0].dist, 1e-12);
  DOUBLES_EQUAL(-1.0, con[0].frame[2], 1e-12);
  DOUBLES_EQUAL(pc[0] - h * s + r * c, con[0].pos[0], 1e-12);  // the rim's lowest point
  DOUBLES_EQUAL(pc[1], con[0].pos[1], 1e-12);
  DOUBLES_EQUAL(1.0 - 0.5 * depth, con[0].pos[2], 1e-12);
}

TEST(CylinderCollision, NormalPointsFromTheCylinderToTheBox) {
  // The box above the cylinder's top cap: the normal is +z; beside its side: +x.
  const mjtNum hb[3] = {0.3, 0.3, 0.3};
  const mjtNum above[3] = {0.2, 0, 1.0 + 0.3 - 0.05};
  mjContact con[kCylinderBoxMaxContacts];
  const mjtNum origin[3] = {0, 0, 0};
  const int n = collide_cylinder_and_box(origin, kIdentity, 2.0, 1.0, above, kIdentity, hb, 0.0, con,
                                         kCylinderBoxMaxContacts);
  CHECK_EQUAL(4, n);  // the small box's four corners over the large cap
  for (int i = 0; i < n; ++i) {
    DOUBLES_EQUAL(1.0, con[i].frame[2], 1e-12);
    DOUBLES_EQUAL(-0.05, con[i].dist, 1e-12);
    DOUBLES_EQUAL(0.3, std::fabs(con[i].pos[1]), 1e-12);
    check_frame_orthonormal(con[i]);
  }
  const mjtNum beside[3] = {2.0 + 0.3 - 0.02, 0, 0};
  const int m = collide_cylinder_and_box(origin, kIdentity, 2.0, 1.0, beside, kIdentity, hb, 0.0, con,
                                         kCylinderBoxMaxContacts);
  CHECK_EQUAL(2, m);  // the side's line across the box's face, clipped to its height
  for (int i = 0; i < m; ++i) {
    DOUBLES_EQUAL(1.0, con[i].frame[0], 1e-12);
    DOUBLES_EQUAL(-0.02, con[i].dist, 1e-12);
    DOUBLES_EQUAL(0.3, std::fabs(con[i].pos[2]), 1e-12);
  }
}

TEST(CylinderCollision, SideAgainstABoxEdgeGivesOneContactOnTheEdge) {
  // A box turned 45 degrees about z presents its vertical edge to the side of an upright cylinder.
  const double q = std::sqrt(0.5);
  const mjtNum rb[9] = {q, -q, 0, q, q, 0, 0, 0, 1};
  const mjtNum hb[3] = {0.5, 0.5, 0.5};
  const double reach = 0.5 * std::sqrt(2.0);  // the edge's distance from the box's centre
  const mjtNum pb[3] = {1.0 + reach - 0.01, 0, 0};
  const mjtNum origin[3] = {0, 0, 0};
  mjContact con[kCylinderBoxMaxContacts];
  const int n = collide_cylinder_and_box(origin, kIdentity, 1.0, 1.0, pb, rb, hb, 0.0, con, kCylinderBoxMaxContacts);
  CHECK_EQUAL(1, n);
  DOUBLES_EQUAL(-0.01, con[0].dist, 1e-9);
  DOUBLES_EQUAL(1.0, con[0].frame[0], 1e-9);
  DOUBLES_EQUAL(1.0 - 0.005, con[0].pos[0], 1e-9);
  DOUBLES_EQUAL(0.0, con[0].pos[1], 1e-9);
}
