// The replacement box-box narrow phase: contacts on the surfaces, normals from geom 1 to geom 2,
// depth equal to the overlap, no contact when separated.
#include <cmath>

#include "sim/box_collision.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill::sim;

namespace {
const mjtNum kIdentity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

void rot_z(double a, mjtNum r[9]) {
  const double c = std::cos(a), s = std::sin(a);
  const mjtNum m[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) r[i] = m[i];
}
}  // namespace

TEST_GROUP(BoxCollision){};

TEST(BoxCollision, SeparatedBoxesGiveNoContact) {
  const mjtNum pa[3] = {0, 0, 0}, ha[3] = {1, 1, 1};
  const mjtNum pb[3] = {0, 0, 2.001}, hb[3] = {1, 1, 1};
  mjContact con[8];
  CHECK_EQUAL(0, collide_boxes(pa, kIdentity, ha, pb, kIdentity, hb, 0.0, con, 8));
}

TEST(BoxCollision, SmallBoxOnLargeFaceGivesItsFourCornersAtTheOverlapDepth) {
  const mjtNum pa[3] = {0, 0, 0}, ha[3] = {5, 5, 1};           // a slab, top face at z = 1
  const mjtNum pb[3] = {0.3, -0.2, 1.4}, hb[3] = {0.5, 0.5, 0.5};  // bottom at z = 0.9: 0.1 deep
  mjContact con[8];
  const int n = collide_boxes(pa, kIdentity, ha, pb, kIdentity, hb, 0.0, con, 8);
  CHECK_EQUAL(4, n);
  for (int i = 0; i < n; ++i) {
    DOUBLES_EQUAL(-0.1, con[i].dist, 1e-12);
    DOUBLES_EQUAL(1.0, con[i].frame[2], 1e-12);  // from a (below) to b (above)
    DOUBLES_EQUAL(0.95, con[i].pos[2], 1e-12);   // midway between the surfaces
    CHECK(std::fabs(con[i].pos[0] - 0.3) <= 0.5 + 1e-12);
    CHECK(std::fabs(con[i].pos[1] + 0.2) <= 0.5 + 1e-12);
  }
}

TEST(BoxCollision, OverhangingBoxIsClippedToTheReferenceFace) {
  // b straddles a's edge at x = 1: contacts only where both overlap, none outside a (no ghosts).
  const mjtNum pa[3] = {0, 0, 0}, ha[3] = {1, 1, 1};
  const mjtNum pb[3] = {1.0, 0, 1.9}, hb[3] = {0.5, 0.5, 1.0};
  mjContact con[8];
  const int n = collide_boxes(pa, kIdentity, ha, pb, kIdentity, hb, 0.0, con, 8);
  CHECK_EQUAL(4, n);
  for (int i = 0; i < n; ++i) {
    CHECK(con[i].pos[0] <= 1.0 + 1e-12);
    CHECK(con[i].pos[0] >= 0.5 - 1e-12);
    DOUBLES_EQUAL(-0.1, con[i].dist, 1e-12);
  }
}

TEST(BoxCollision, NormalFollowsGeomOrder) {
  const mjtNum pa[3] = {0, 0, 0}, ha[3] = {1, 1, 1};
  const mjtNum pb[3] = {1.95, 0, 0}, hb[3] = {1, 1, 1};
  mjContact con[8];
  const int n = collide_boxes(pb, kIdentity, hb, pa, kIdentity, ha, 0.0, con, 8);
  CHECK(n >= 1);
  DOUBLES_EQUAL(-1.0, con[0].frame[0], 1e-12);  // from b (at +x) towards a
  DOUBLES_EQUAL(-0.05, con[0].dist, 1e-12);
  // The frame is orthonormal.
  const mjtNum* f = con[0].frame;
  DOUBLES_EQUAL(0.0, f[0] * f[3] + f[1] * f[4] + f[2] * f[5], 1e-12);
  DOUBLES_EQUAL(0.0, f[0] * f[6] + f[1] * f[7] + f[2] * f[8], 1e-12);
  DOUBLES_EQUAL(1.0, f[3] * f[3] + f[4] * f[4] + f[5] * f[5], 1e-12);
}

TEST(BoxCollision, CrossedEdgesGiveOneContactAtTheirClosestPoints) {
  // Two long bars turned 45 degrees about different axes touching edge on edge.
  const mjtNum ha[3] = {2, 0.1, 0.1}, hb[3] = {0.1, 2, 0.1};
  mjtNum ra[9] = {1, 0, 0, 0, std::sqrt(0.5), -std::sqrt(0.5), 0, std::sqrt(0.5), std::sqrt(0.5)};  // about x
  mjtNum rb[9] = {std::sqrt(0.5), 0, std::sqrt(0.5), 0, 1, 0, -std::sqrt(0.5), 0, std::sqrt(0.5)};  // about y
  const double reach = 0.1 * std::sqrt(2.0);  // edge height of each bar above its centre
  const mjtNum pa[3] = {0, 0, 0}, pb[3] = {0, 0, 2 * reach - 0.01};
  mjContact con[8];
  const int n = collide_boxes(pa, ra, ha, pb, rb, hb, 0.0, con, 8);
  CHECK_EQUAL(1, n);
  DOUBLES_EQUAL(-0.01, con[0].dist, 1e-9);
  DOUBLES_EQUAL(1.0, con[0].frame[2], 1e-9);
  DOUBLES_EQUAL(0.0, con[0].pos[0], 1e-9);
  DOUBLES_EQUAL(0.0, con[0].pos[1], 1e-9);
  DOUBLES_EQUAL(reach - 0.005, con[0].pos[2], 1e-9);
}

TEST(BoxCollision, RotatedBoxOnFaceKeepsContactsInsideBothBoxes) {
  const mjtNum pa[3] = {0, 0, 0}, ha[3] = {1, 1, 1};
  mjtNum rb[9];
  rot_z(0.3, rb);
  const mjtNum pb[3] = {0.9, 0.2, 1.45}, hb[3] = {0.4, 0.3, 0.5};
  mjContact con[8];
  const int n = collide_boxes(pa, kIdentity, ha, pb, rb, hb, 0.0, con, 8);
  CHECK(n >= 3);
  for (int i = 0; i < n; ++i) {
    CHECK(std::fabs(con[i].pos[0]) <= 1.0 + 1e-9);
    CHECK(std::fabs(con[i].pos[1]) <= 1.0 + 1e-9);
    DOUBLES_EQUAL(-0.05, con[i].dist, 1e-9);
  }
}
