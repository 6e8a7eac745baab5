// firmware/skill/pattern_motion_selection: seed 000 Eq. (1) and the Fig. 2 zones at their boundaries.
#include "skill/pattern_motion_selection.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

TEST_GROUP(PatternMotionSelection){ControllerSettings s;};

TEST(PatternMotionSelection, LearnsOnlyWhenAfterIsBelowATenthOfBefore) {
  // Eq. (1) is strict: F_after < 0.1 F_before.
  CHECK_TRUE(select_pattern_motion({10000, 999, MotionPrimitive::kXPlus}, s).learn);
  const SelectionDecision at = select_pattern_motion({10000, 1000, MotionPrimitive::kXPlus}, s);
  CHECK_FALSE(at.learn);
  CHECK_EQUAL(static_cast<int>(Zone::kRecall), static_cast<int>(at.zone));
  CHECK_EQUAL(static_cast<int>(Zone::kLearning),
              static_cast<int>(select_pattern_motion({10000, 999, MotionPrimitive::kXPlus}, s).zone));
}

TEST(PatternMotionSelection, RatioIsASetting) {
  s.learn_ratio_permille = 300;
  CHECK_TRUE(select_pattern_motion({10000, 2999, MotionPrimitive::kYMinus}, s).learn);
  CHECK_FALSE(select_pattern_motion({10000, 3000, MotionPrimitive::kYMinus}, s).learn);
}

TEST(PatternMotionSelection, NeverLearnsMotionsAlongZ) {
  const SelectionDecision up = select_pattern_motion({10000, 0, MotionPrimitive::kZPlus}, s);
  CHECK_EQUAL(static_cast<int>(Zone::kLearning), static_cast<int>(up.zone));
  CHECK_FALSE(up.learn);
  CHECK_FALSE(select_pattern_motion({10000, 0, MotionPrimitive::kZMinus}, s).learn);
  CHECK_TRUE(select_pattern_motion({10000, 0, MotionPrimitive::kRzPlus}, s).learn);
}

TEST(PatternMotionSelection, NeverLearnsFromFreeSpace) {
  s.learn_min_merit_milli = s.contact_merit_milli;  // isolate the free-space exclusion
  CHECK_FALSE(select_pattern_motion({s.contact_merit_milli - 1, 0, MotionPrimitive::kXPlus}, s).learn);
  CHECK_TRUE(select_pattern_motion({s.contact_merit_milli, 0, MotionPrimitive::kXPlus}, s).learn);
}

TEST(PatternMotionSelection, LearnsOnlyFromAContactAtTheMinimumForceValue) {
  // seed 000 §3.2.1: learning starts once a minimum force value is reached; a light contact that a
  // correction cleared is in the learning zone but is not learned.
  s.learn_min_merit_milli = 8000;
  const SelectionDecision light = select_pattern_motion({s.learn_min_merit_milli - 1, 0, MotionPrimitive::kXPlus}, s);
  CHECK_EQUAL(static_cast<int>(Zone::kLearning), static_cast<int>(light.zone));
  CHECK_FALSE(light.learn);
  CHECK_TRUE(select_pattern_motion({s.learn_min_merit_milli, 0, MotionPrimitive::kXPlus}, s).learn);
}

TEST(PatternMotionSelection, ErrorRecoveryAtOrAboveTheLimit) {
  CHECK_EQUAL(static_cast<int>(Zone::kErrorRecovery),
              static_cast<int>(select_pattern_motion({s.merit_limit_milli, 0, MotionPrimitive::kXPlus}, s).zone));
  CHECK_EQUAL(static_cast<int>(Zone::kErrorRecovery),
              static_cast<int>(select_pattern_motion({1000, s.merit_limit_milli, MotionPrimitive::kXPlus}, s).zone));
  CHECK_FALSE(select_pattern_motion({s.merit_limit_milli, 0, MotionPrimitive::kXPlus}, s).learn);
  CHECK_EQUAL(static_cast<int>(Zone::kLearning),
              static_cast<int>(select_pattern_motion({s.merit_limit_milli - 1, 0, MotionPrimitive::kXPlus}, s).zone));
}

TEST(PatternMotionSelection, LearningCanBeSwitchedOff) {
  s.online_learning = false;
  const SelectionDecision d = select_pattern_motion({10000, 0, MotionPrimitive::kXPlus}, s);
  CHECK_EQUAL(static_cast<int>(Zone::kLearning), static_cast<int>(d.zone));
  CHECK_FALSE(d.learn);
}

TEST(PatternMotionSelection, ZeroBeforeIsNeverALearningZone) {
  CHECK_EQUAL(static_cast<int>(Zone::kRecall), static_cast<int>(select_pattern_motion({0, 0, MotionPrimitive::kXPlus}, s).zone));
}
