// The hole as one stand-in geom: the contacts MuJoCo gets for the circle's peg are exactly those
// of our cylinder-box narrow phase against each of the hole's boxes, with the normal turned to
// point from the stand-in (geom 1) to the peg; the square keeps its box geoms.
#include <cmath>
#include <vector>

#include "sim/cell.hpp"
#include "sim/cylinder_collision.hpp"
#include "sim/scene.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill::sim;

// MuJoCo's XML compiler keeps process-wide caches (see cell_test.cpp): leak check off.
TEST_GROUP(HoleCollision) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(HoleCollision, StandInGivesEachBoxsContactsWithTheNormalTowardsThePeg) {
  SceneParams p;
  p.peg = PegShape::kCircle;
  Cell cell(p);
  cell.reset({0.7, 0.8, 0});
  // Down onto the chamfer: 4 mm above the top surface, the chamfer 5 mm wide.
  int touching = 0;
  for (int i = 0; i < 200 && touching == 0; ++i) {
    cell.command_increment(0, 0, -0.1e-3, 0);
    cell.settle();
    touching = cell.contact_count();
  }
  CHECK(touching > 0);
  const mjModel* m = cell.model();
  const mjData* d = cell.data();
  const int peg = mj_name2id(m, mjOBJ_GEOM, "peg");
  const int hole = mj_name2id(m, mjOBJ_GEOM, "hole");
  CHECK(peg >= 0 && hole >= 0);
  CHECK_EQUAL(mjGEOM_ELLIPSOID, m->geom_type[hole]);
  // The same narrow phase on the scene's boxes, one by one.
  std::vector<mjContact> expected(200);
  int n = 0;
  for (const HoleBox& b : hole_boxes(p)) {
    n += collide_cylinder_and_box(d->geom_xpos + 3 * peg, d->geom_xmat + 9 * peg, m->geom_size[3 * peg],
                                  m->geom_size[3 * peg + 1], b.centre, b.rotation, b.half, 0.0, expected.data() + n,
                                  kCylinderBoxMaxContacts);
  }
  CHECK_EQUAL(n, d->ncon);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    CHECK_EQUAL(hole, c.geom1);
    CHECK_EQUAL(peg, c.geom2);
    DOUBLES_EQUAL(expected[i].dist, c.dist, 1e-9);
    for (int k = 0; k < 3; ++k) {
      DOUBLES_EQUAL(expected[i].pos[k], c.pos[k], 1e-9);
      DOUBLES_EQUAL(-expected[i].frame[k], c.frame[k], 1e-9);  // from the hole to the peg
    }
  }
  // On the chamfer the normal has the peg pushed up and towards the hole's axis.
  CHECK(d->contact[0].frame[2] > 0.5);
}

TEST(HoleCollision, SquareBoxGeomsOnlyWhenAsked) {
  SceneParams p;
  p.hole_box_geoms = true;
  Cell cell(p);
  CHECK_EQUAL(-1, mj_name2id(cell.model(), mjOBJ_GEOM, "hole"));
  CHECK(mj_name2id(cell.model(), mjOBJ_GEOM, "wall0") >= 0);
  CHECK_EQUAL(0, cell.model()->nnumeric);
}

// The square's hole as one stand-in geom moves like its box geoms: the same contacts (MuJoCo may
// list them in another order, so the solver's result can differ in its last bits), the same
// settling, pose and wrench after every move.
TEST(HoleCollision, SquareAsOneGeomMovesExactlyLikeItsBoxGeoms) {
  SceneParams geoms;
  geoms.hole_box_geoms = true;
  Cell a(SceneParams{}), b(geoms);
  const Offset o{0.7, 0.8, 0.8};
  a.reset(o);
  b.reset(o);
  float max_fz = 0;
  int touched = 0;
  for (int i = 0; i < 60; ++i) {  // down onto the chamfer (first touch after about 42 moves) and on
    a.command_increment(0, 0, -0.2e-3, 0);
    b.command_increment(0, 0, -0.2e-3, 0);
    const SettleResult ra = a.settle(), rb = b.settle();
    CHECK(std::abs(ra.steps - rb.steps) <= 1);
    CHECK_EQUAL(b.contact_count(), a.contact_count());
    const ftskill::Wrench wa = a.contact_wrench(), wb = b.contact_wrench();
    DOUBLES_EQUAL(wb.fx, wa.fx, 1e-3);
    DOUBLES_EQUAL(wb.fy, wa.fy, 1e-3);
    DOUBLES_EQUAL(wb.fz, wa.fz, 1e-3);
    DOUBLES_EQUAL(wb.mz, wa.mz, 1e-5);
    DOUBLES_EQUAL(b.pose().x_m, a.pose().x_m, 1e-9);
    DOUBLES_EQUAL(b.pose().z_m, a.pose().z_m, 1e-9);
    CHECK_EQUAL(0, a.ghost_contacts());
    if (a.contact_count() > 0) ++touched;
    if (wa.fz > max_fz) max_fz = wa.fz;
  }
  CHECK(touched > 5);
  CHECK(max_fz > 5.0f);
}
