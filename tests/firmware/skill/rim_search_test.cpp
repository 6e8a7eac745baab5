// firmware/skill/rim_search: started by an absorbed Z-, both sweeps within the span and the bound,
// ended by a release; paused while the peg overhangs; only for chamferless rules.
#include "skill/rim_search.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

namespace {

Measurement press(std::uint32_t merit_milli, Unorm mx = kUnormHalf) {
  Measurement m;
  m.merit_milli = merit_milli;
  m.pattern.v[3] = mx;
  return m;
}

int as_int(MotionPrimitive m) { return static_cast<int>(m); }

}  // namespace

TEST_GROUP(RimSearch) {
  RimSearch r;
  ControllerSettings s;
  std::int32_t rz = 0;
  // One measurement; the returned rotation is made (rz follows it).
  MotionPrimitive step(const Measurement& m, bool absorbed = false, MotionPrimitive last = MotionPrimitive::kNone) {
    const MotionPrimitive out = r.next(m, true, absorbed, rz, last, s);
    if (out == MotionPrimitive::kRzPlus) rz += s.alignment_step_mdeg;
    if (out == MotionPrimitive::kRzMinus) rz -= s.alignment_step_mdeg;
    return out;
  }
  void setup() override { s.rim_search_span_mdeg = 300; }
};

TEST(RimSearch, NothingUntilAZMinusIsAbsorbed) {
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(step(press(20000))));
  CHECK_FALSE(r.active());
}

TEST(RimSearch, AnAbsorbedZMinusStartsTurningRzMinusFirst) {
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(step(press(20000), true)));
  CHECK_TRUE(r.active());
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(step(press(18000))));  // within 3 N of the press
}

TEST(RimSearch, TheLastRotationSetsTheFirstDirection) {
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(step(press(20000), true, MotionPrimitive::kRzPlus)));
}

TEST(RimSearch, SweepsOneWayToTheSpanThenTheOtherThenEnds) {
  (void)step(press(20000), true);
  while (rz > -s.rim_search_span_mdeg) CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(step(press(20000))));
  CHECK_EQUAL(-s.rim_search_span_mdeg, rz);
  while (rz < s.rim_search_span_mdeg) CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(step(press(20000))));
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(step(press(20000))));
  CHECK_FALSE(r.active());
}

TEST(RimSearch, TheSweepStaysWithinTheRecoveryBoundOfTheStart) {
  s.max_recovery_rotation_mdeg = 200;
  rz = -100;  // the search begins 0.1 deg from where the insertion started
  (void)step(press(20000), true);
  CHECK_EQUAL(-200, rz);
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(step(press(20000))));  // -300 would pass the bound
}

TEST(RimSearch, AReleaseOfMoreThanTheSettingEndsIt) {
  (void)step(press(20000), true);
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(step(press(20000 - s.rim_release_milli - 1))));
  CHECK_FALSE(r.active());
}

TEST(RimSearch, AnOverhangingPegPausesTheSearch) {
  (void)step(press(20000), true);
  const Unorm overhang = static_cast<Unorm>(kUnormHalf + s.rim_overhang + 1);
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(step(press(20000, overhang))));
  CHECK_TRUE(r.active());
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(step(press(20000))));
}

TEST(RimSearch, OnlyForChamferlessRulesAndWhenSwitchedOn) {
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(r.next(press(20000), false, true, 0, MotionPrimitive::kNone, s)));
  CHECK_FALSE(r.active());
  s.rim_search = false;
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(r.next(press(20000), true, true, 0, MotionPrimitive::kNone, s)));
  CHECK_FALSE(r.active());
}

TEST(RimSearch, CancelEndsIt) {
  (void)step(press(20000), true);
  r.cancel();
  CHECK_EQUAL(as_int(MotionPrimitive::kNone), as_int(step(press(20000))));
}
