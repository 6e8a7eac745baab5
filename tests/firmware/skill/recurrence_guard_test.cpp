// firmware/skill/recurrence_guard: motions back to a remembered pose are replaced, best candidate
// first; rotation runs, the wind-up block, the rotation bound and the window's lifetime.
#include "skill/recurrence_guard.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

namespace {

constexpr Unorm kPos = kUnormHalf + 4000;  // clearly outside the dead band
constexpr Unorm kNeg = kUnormHalf - 4000;

NormalisedWrench pattern(Unorm fx, Unorm fy, Unorm mz) {
  NormalisedWrench p;
  p.v[0] = fx;
  p.v[1] = fy;
  p.v[5] = mz;
  return p;
}

int as_int(MotionPrimitive m) { return static_cast<int>(m); }

}  // namespace

TEST_GROUP(RecurrenceGuard) {
  RecurrenceGuard g;
  ControllerSettings s;
  void setup() override { g.start(); }
  // One contact decision as the controller makes it: avoid, then made with what goes out.
  MotionPrimitive decide(MotionPrimitive m, const NormalisedWrench& p, bool absorbed = false) {
    const MotionPrimitive out = g.avoid(m, p, absorbed, s);
    g.made(out, 0, s);
    return out;
  }
};

TEST(RecurrenceGuard, ANewPoseGoesOutUnchanged) {
  const NormalisedWrench p = pattern(kPos, kUnormHalf, kPos);
  CHECK_EQUAL(as_int(MotionPrimitive::kXPlus), as_int(decide(MotionPrimitive::kXPlus, p)));
  CHECK_EQUAL(as_int(MotionPrimitive::kYPlus), as_int(decide(MotionPrimitive::kYPlus, p)));
}

TEST(RecurrenceGuard, ATranslationBackBecomesTheRotationMzAsksFor) {
  const NormalisedWrench p = pattern(kPos, kUnormHalf, kPos);
  (void)decide(MotionPrimitive::kXPlus, p);
  CHECK_TRUE(g.visited(MotionPrimitive::kXMinus, s));
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(decide(MotionPrimitive::kXMinus, p)));
  CHECK_EQUAL(s.alignment_step_mdeg, g.rz_mdeg());
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(g.last_rotation()));
}

TEST(RecurrenceGuard, WithoutMzTheTranslationAlongTheLateralForceGoesFirst) {
  const NormalisedWrench p = pattern(kPos, kNeg, kUnormHalf);
  (void)decide(MotionPrimitive::kXPlus, p);
  CHECK_EQUAL(as_int(MotionPrimitive::kXPlusYMinus), as_int(decide(MotionPrimitive::kXMinus, p)));
}

TEST(RecurrenceGuard, ARotationRunTurnsRecalledTranslationsWhileMzKeepsItsSign) {
  const NormalisedWrench asks = pattern(kPos, kUnormHalf, kPos);
  (void)decide(MotionPrimitive::kXPlus, asks);
  (void)decide(MotionPrimitive::kXMinus, asks);  // replaced by Rz+: the run starts
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(decide(MotionPrimitive::kYPlus, asks)));
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(decide(MotionPrimitive::kXMinus, asks)));
  // Mz lost its sign: the run ends and the network's translation goes out.
  const NormalisedWrench no_mz = pattern(kPos, kUnormHalf, kUnormHalf);
  CHECK_EQUAL(as_int(MotionPrimitive::kYPlus), as_int(decide(MotionPrimitive::kYPlus, no_mz)));
}

TEST(RecurrenceGuard, WithoutRotationRunsTheNextTranslationGoesOut) {
  s.rotation_runs = false;
  const NormalisedWrench asks = pattern(kPos, kUnormHalf, kPos);
  (void)decide(MotionPrimitive::kXPlus, asks);
  (void)decide(MotionPrimitive::kXMinus, asks);
  CHECK_EQUAL(as_int(MotionPrimitive::kYPlus), as_int(decide(MotionPrimitive::kYPlus, asks)));
}

TEST(RecurrenceGuard, AZMinusRightAfterAnAbsorbedOneIsReplaced) {
  const NormalisedWrench flat = pattern(kUnormHalf, kUnormHalf, kUnormHalf);
  // No Mz, no lateral force, no rotation made yet: Rz- first.
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(decide(MotionPrimitive::kZMinus, flat, true)));
  CHECK_EQUAL(as_int(MotionPrimitive::kZMinus), as_int(decide(MotionPrimitive::kZMinus, flat, false)));
}

TEST(RecurrenceGuard, ARotationThatWoundUpMzIsBlockedForOneDecision) {
  const NormalisedWrench asks = pattern(kUnormHalf, kUnormHalf, kPos);
  g.made(MotionPrimitive::kRzPlus, 100, s);  // decided with Mz 100 mN·m
  g.rotation_check(true, 100 + s.rotation_block_mNm + 1, s);
  const MotionPrimitive out = g.avoid(MotionPrimitive::kRzPlus, asks, false, s);
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(out));
  g.rotation_check(true, 100 + s.rotation_block_mNm, s);  // grew by no more than the setting
  CHECK_EQUAL(as_int(MotionPrimitive::kRzPlus), as_int(g.avoid(MotionPrimitive::kRzPlus, asks, false, s)));
}

TEST(RecurrenceGuard, NoReplacementTurnsThePegPastItsBound) {
  s.max_recovery_rotation_mdeg = s.alignment_step_mdeg;
  const NormalisedWrench asks = pattern(kUnormHalf, kUnormHalf, kPos);
  g.made(MotionPrimitive::kRzPlus, 0, s);  // at the bound
  (void)decide(MotionPrimitive::kXPlus, asks);
  // Back to a remembered pose: Rz+ (what Mz asks for) would pass the bound, the other rotation goes.
  CHECK_EQUAL(as_int(MotionPrimitive::kRzMinus), as_int(decide(MotionPrimitive::kXMinus, asks)));
  CHECK_TRUE(g.rz_mdeg() <= s.max_recovery_rotation_mdeg);
}

TEST(RecurrenceGuard, SwitchedOffEveryMotionGoesOut) {
  s.rotate_on_recurrence = false;
  const NormalisedWrench asks = pattern(kPos, kUnormHalf, kPos);
  (void)decide(MotionPrimitive::kXPlus, asks);
  CHECK_EQUAL(as_int(MotionPrimitive::kXMinus), as_int(decide(MotionPrimitive::kXMinus, asks)));
}

TEST(RecurrenceGuard, ACountedZMinusForgetsTheWindow) {
  const NormalisedWrench asks = pattern(kPos, kUnormHalf, kPos);
  (void)decide(MotionPrimitive::kXPlus, asks);
  g.progressed();
  CHECK_FALSE(g.visited(MotionPrimitive::kXMinus, s));
  CHECK_EQUAL(as_int(MotionPrimitive::kXMinus), as_int(decide(MotionPrimitive::kXMinus, asks)));
}

TEST(RecurrenceGuard, FreeSpaceStepsAndTakeBacksAreRemembered) {
  g.descended(s);  // remembers the origin, then goes one insertion step down
  CHECK_TRUE(g.visited(MotionPrimitive::kZPlus, s));  // alignment step = insertion step: back at the origin
  g.lifted(s.insertion_step_um, 0);  // back at the origin, the pressed depth up
  CHECK_TRUE(g.visited(MotionPrimitive::kZMinus, s));
}

TEST(RecurrenceGuard, TheWindowHoldsItsCapacityOfPoses) {
  const NormalisedWrench none = pattern(kUnormHalf, kUnormHalf, kUnormHalf);
  s.rotate_on_recurrence = false;
  for (std::size_t i = 0; i < RecurrenceGuard::kRecurrenceWindow + 1; ++i) (void)decide(MotionPrimitive::kXPlus, none);
  // The origin was the first remembered pose and has been overwritten; the pose one step on has not.
  for (std::size_t i = 0; i < RecurrenceGuard::kRecurrenceWindow + 1; ++i) g.made(MotionPrimitive::kXMinus, 0, s);
  CHECK_FALSE(g.visited(MotionPrimitive::kNone, s));
  CHECK_TRUE(g.visited(MotionPrimitive::kXPlus, s));
}
