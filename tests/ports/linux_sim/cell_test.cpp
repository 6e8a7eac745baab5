// The simulated cell: contact signs at first touch (the conventions of cell.hpp and the behaviour
// recorded in docs/experiments.md, "Physics validation (no firmware)"), no ghost contacts, and the naive rule controller
// reaching three-quarter depth from the seed's Table I offsets with all three pegs.
#include <cmath>
#include <cstdio>

#include "sim/cell.hpp"
#include "sim/rule_controller.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill;
using namespace ftskill::sim;

namespace {

// Lower the peg from its start until the first settled contact with |f| > 1 N (or give up).
Wrench first_touch(Cell& cell, const Offset& o) {
  cell.reset(o);
  for (int i = 0; i < 200; ++i) {
    cell.command_increment(0, 0, -0.1e-3, 0);
    cell.settle();
    const Wrench w = cell.contact_wrench();
    if (std::sqrt(w.fx * w.fx + w.fy * w.fy + w.fz * w.fz) > 1.0f) return w;
  }
  FAIL("no contact");
  return {};
}

const Offset kTableOne[4] = {{0.7, 0.8, 0.8}, {-0.8, 1.1, -0.8}, {-0.7, -0.5, 0.8}, {0.8, -0.9, -0.8}};

}  // namespace

// MuJoCo's XML compiler keeps process-wide caches allocated with new on the first load;
// they are not leaks of ours, so the new/delete leak check is off around these tests.
TEST_GROUP(Cell) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(Cell, CentredPegSlidesToThreeQuarterDepthWithoutContact) {
  Cell cell(SceneParams{});
  cell.reset({0, 0, 0});
  int contacts = 0;
  while (!cell.inserted() && cell.depth_m() < 0.045) {
    cell.command_increment(0, 0, -1e-3, 0);
    cell.settle();
    contacts += cell.contact_count();
  }
  CHECK(cell.inserted());
  CHECK_EQUAL(0, contacts);
}

TEST(Cell, APegBesideThePartAtThreeQuarterDepthIsNotInserted) {
  SceneParams chamferless;
  chamferless.chamfer_mm = 0.0;
  Cell cell(chamferless);
  cell.reset({0, 0, 0});
  // 26 mm along the diagonal in free space, where the peg of a chamferless run once walked: past the
  // corner of the part (its walls are 15 mm boxes along the sides), beside its walls.
  for (int i = 0; i < 26; ++i) {
    cell.command_increment(-1e-3, -1e-3, 0, 0);
    cell.settle();
  }
  for (int i = 0; i < 60 && cell.depth_m() < 0.040; ++i) {  // down past the top surface, nothing below
    cell.command_increment(0, 0, -1e-3, 0);
    cell.settle();
  }
  CHECK(cell.depth_m() >= SceneParams{}.three_quarter_depth_mm() * 1e-3);
  CHECK_FALSE(cell.inserted());
}

TEST(Cell, ChamferPushesThePegTowardsTheHoleCentre) {
  SceneParams p;
  Cell cell(p);
  const Wrench w = first_touch(cell, {0.0, 0.8, 0.0});  // offset +y only: one chamfer face
  CHECK(w.fz > 0.0f);                                   // pressed down: the part pushes up
  CHECK(w.fy < 0.0f);                                   // towards the centre
  DOUBLES_EQUAL(0.0, w.fx, 0.05 * std::fabs(w.fz));
  // Sliding friction on a 45-degree face: fy / fz = -(1 - mu) / (1 + mu).
  DOUBLES_EQUAL(-(1 - p.friction) / (1 + p.friction), w.fy / w.fz, 0.03);
  CHECK_EQUAL(0, cell.ghost_contacts());
}

TEST(Cell, FirstContactForceSignsMatchTheOffsetForEveryTableOneOffset) {
  Cell cell(SceneParams{});
  for (const Offset& o : kTableOne) {
    const Wrench w = first_touch(cell, o);
    CHECK(w.fz > 0.0f);
    // The larger offset component always shows with the opposite sign (towards the centre).
    if (std::fabs(o.dx_mm) > std::fabs(o.dy_mm)) {
      CHECK(w.fx * o.dx_mm < 0.0);
    } else {
      CHECK(w.fy * o.dy_mm < 0.0);
    }
  }
}

TEST(Cell, RotationOffsetGivesAnOppositeMoment) {
  Cell cell(SceneParams{});
  for (double drz : {0.8, -0.8}) {
    cell.reset({0, 0, drz});
    // A square peg turned 0.8 degrees jams on the chamfer corners while going down.
    Wrench w{};
    for (int i = 0; i < 200 && std::fabs(w.mz) < 0.005f; ++i) {
      cell.command_increment(0, 0, -0.1e-3, 0);
      cell.settle();
      w = cell.contact_wrench();
    }
    CHECK(w.mz * drz < 0.0);
  }
}

TEST(Cell, ChamferlessLandingShowsTheSideInTheMomentsOnly) {
  SceneParams p;
  p.chamfer_mm = 0.0;
  Cell cell(p);
  const Wrench w = first_touch(cell, {0.7, 0.0, 0.0});
  cell.command_increment(0, 0, -0.4e-3, 0);  // press to about 20 N
  cell.settle();
  const Wrench pressed = cell.contact_wrench();
  CHECK(w.fz > 0.0f);
  CHECK(pressed.fz > 15.0f);
  DOUBLES_EQUAL(0.0, pressed.fx, 0.02 * pressed.fz);
  // Landed on the +x rim: the reaction acts at x > 0, so my = -x fz < 0, mx ~ 0. The lever is
  // the rim strip's centre, between the hole edge (12.55 mm) and the peg edge (13.2 mm), from the
  // peg axis at x = 0.7 mm.
  const double lever = -pressed.my / pressed.fz;
  CHECK(lever > 0.01255 - 0.0007 && lever < 0.0132 - 0.0007);
  DOUBLES_EQUAL(0.0, pressed.mx, 0.002);
  CHECK_EQUAL(0, cell.ghost_contacts());
}

TEST(Cell, MovesAreInTheToolFrame) {
  Cell cell(SceneParams{});
  cell.reset({0, 0, 90.0});  // turned a quarter turn: tool +x is world +y
  cell.command_primitive(MotionPrimitive::kXPlus, 1.0, 0.1);
  cell.settle();
  DOUBLES_EQUAL(0.0, cell.pose().x_m, 2e-6);
  DOUBLES_EQUAL(1e-3, cell.pose().y_m, 2e-6);
}

TEST(Cell, RuleControllerInsertsFromEveryTableOneOffsetWithEveryPeg) {
  for (PegShape shape : {PegShape::kSquare, PegShape::kCircle, PegShape::kRadiusedSquare}) {
    SceneParams p;
    p.peg = shape;
    Cell cell(p);
    for (Offset o : kTableOne) {
      if (shape == PegShape::kCircle) o.drz_deg = 0.0;  // Table III: no rotation for the circle
      const EpisodeResult r = run_rule_episode(cell, o);
      if (!r.inserted) {
        std::printf("%s (%.1f, %.1f, %.1f): not inserted after %d motions\n", to_string(shape), o.dx_mm, o.dy_mm,
                    o.drz_deg, r.total_motions);
      }
      CHECK(r.inserted);
      CHECK(r.total_motions > 140 && r.total_motions < 200);
      CHECK(r.alignment_motions > 0);
      CHECK(r.peak_force_n < 40.0);  // the seed's force limit
      CHECK(r.first_contact_seen);
    }
  }
}

TEST(Cell, RestartingAnEpisodeReproducesItExactly) {
  Cell cell(SceneParams{});
  const EpisodeResult a = run_rule_episode(cell, kTableOne[1]);
  const Pose pa = cell.pose();
  const EpisodeResult b = run_rule_episode(cell, kTableOne[1]);
  const Pose pb = cell.pose();
  CHECK_EQUAL(a.total_motions, b.total_motions);
  CHECK_EQUAL(a.physics_steps, b.physics_steps);
  DOUBLES_EQUAL(pa.x_m, pb.x_m, 0.0);
  DOUBLES_EQUAL(pa.rz_rad, pb.rz_rad, 0.0);
}
