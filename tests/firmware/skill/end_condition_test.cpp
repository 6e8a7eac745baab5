// firmware/skill/end_condition: counted Z- progress, the Z+ take-back of depth, the pressed depth.
#include "skill/end_condition.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

namespace {

ControllerSettings settings() {
  ControllerSettings s;
  s.insertion_step_um = 100;
  s.alignment_step_um = 40;
  s.z_progress_merit_milli = 2000;
  return s;
}

}  // namespace

TEST_GROUP(EndCondition){EndCondition e{settings()}; void setup() override { e.start(); }};

TEST(EndCondition, NothingIsJudgedWithoutAZMinus) {
  CHECK_EQUAL(static_cast<int>(EndCondition::Verdict::kNone), static_cast<int>(e.judge(true, 30000)));
  CHECK_EQUAL(0, e.depth_um());
  CHECK_FALSE(e.blocked());
}

TEST(EndCondition, AZMinusIntoFreeSpaceCounts) {
  e.z_minus_issued(0);
  CHECK_EQUAL(static_cast<int>(EndCondition::Verdict::kMoved), static_cast<int>(e.judge(false, 0)));
  CHECK_EQUAL(100, e.depth_um());
  CHECK_EQUAL(1u, e.progress());
  // Judged once: the next measurement judges nothing.
  CHECK_EQUAL(static_cast<int>(EndCondition::Verdict::kNone), static_cast<int>(e.judge(false, 0)));
}

TEST(EndCondition, AZMinusCountsWhenTheContactFirmedUpByLessThanTheSetting) {
  e.z_minus_issued(10000);
  CHECK_EQUAL(static_cast<int>(EndCondition::Verdict::kMoved), static_cast<int>(e.judge(true, 11999)));
  e.z_minus_issued(10000);
  CHECK_EQUAL(static_cast<int>(EndCondition::Verdict::kAbsorbed), static_cast<int>(e.judge(true, 12000)));
  CHECK_EQUAL(100, e.depth_um());
}

TEST(EndCondition, AnAbsorbedZMinusPressesDeeperAndBlocksUntilTheNextJudgement) {
  e.z_minus_issued(10000);
  (void)e.judge(true, 20000);
  e.z_minus_issued(20000);
  (void)e.judge(true, 30000);
  CHECK_TRUE(e.blocked());
  CHECK_EQUAL(200, e.pressed_um());
  CHECK_EQUAL(0, e.depth_um());
  (void)e.judge(true, 30000);  // nothing issued: not blocked any more, the press stays
  CHECK_FALSE(e.blocked());
  CHECK_EQUAL(200, e.pressed_um());
  e.z_minus_issued(30000);
  (void)e.judge(false, 0);  // the peg followed the command down
  CHECK_EQUAL(0, e.pressed_um());
  CHECK_EQUAL(100, e.depth_um());
}

TEST(EndCondition, AZPlusTakesOneAlignmentStepOffDepthAndPressNeverBelowZero) {
  for (int i = 0; i < 3; ++i) {
    e.z_minus_issued(0);
    (void)e.judge(false, 0);
  }
  e.z_minus_issued(10000);
  (void)e.judge(true, 15000);  // absorbed: pressed 100
  e.z_plus_issued();
  CHECK_EQUAL(260, e.depth_um());
  CHECK_EQUAL(2u, e.progress());  // whole insertion steps
  CHECK_EQUAL(60, e.pressed_um());
  e.z_plus_issued();
  e.z_plus_issued();
  CHECK_EQUAL(0, e.pressed_um());
  for (int i = 0; i < 10; ++i) e.z_plus_issued();
  CHECK_EQUAL(0, e.depth_um());
}

TEST(EndCondition, ReachedAtTheConfiguredCountOfInsertionSteps) {
  for (int i = 0; i < 4; ++i) {
    CHECK_FALSE(e.reached(4));
    e.z_minus_issued(0);
    (void)e.judge(false, 0);
  }
  CHECK_TRUE(e.reached(4));
  CHECK_TRUE(e.reached(0));
}

TEST(EndCondition, TakePressReturnsAndClearsThePressedDepth) {
  e.z_minus_issued(10000);
  (void)e.judge(true, 20000);
  CHECK_EQUAL(100, e.take_press());
  CHECK_EQUAL(0, e.pressed_um());
  CHECK_EQUAL(0, e.take_press());
}

TEST(EndCondition, ARepositionForgetsTheZMinusUnderEvaluationAndThePress) {
  e.z_minus_issued(10000);
  (void)e.judge(true, 20000);
  e.z_minus_issued(20000);
  e.repositioned();
  CHECK_EQUAL(0, e.pressed_um());
  CHECK_EQUAL(static_cast<int>(EndCondition::Verdict::kNone), static_cast<int>(e.judge(false, 0)));
  CHECK_EQUAL(0, e.depth_um());
}

TEST(EndCondition, StartForgetsEverything) {
  e.z_minus_issued(0);
  (void)e.judge(false, 0);
  e.z_minus_issued(10000);
  (void)e.judge(true, 20000);
  e.start();
  CHECK_EQUAL(0, e.depth_um());
  CHECK_EQUAL(0, e.pressed_um());
  CHECK_FALSE(e.blocked());
}
