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

TEST(HoleCollision, SquareKeepsItsBoxGeoms) {
  SceneParams p;
  Cell cell(p);
  CHECK_EQUAL(-1, mj_name2id(cell.model(), mjOBJ_GEOM, "hole"));
  CHECK(mj_name2id(cell.model(), mjOBJ_GEOM, "wall0") >= 0);
  CHECK_EQUAL(0, cell.model()->nnumeric);
}
