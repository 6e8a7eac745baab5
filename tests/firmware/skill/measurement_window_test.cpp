// firmware/skill/measurement_window: settle, average (rounded), Mz, the guard flag and the veto.
#include "skill/measurement_window.hpp"

#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

namespace {

Percept sample(Unorm fx, std::uint32_t merit, std::int32_t mz) {
  Percept p;
  p.pattern.v[0] = fx;
  p.merit_milli = merit;
  p.moment_mNm[2] = mz;
  return p;
}

}  // namespace

TEST_GROUP(MeasurementWindow){MeasurementWindow w;};

TEST(MeasurementWindow, SkipsTheSettleSamplesThenCompletesOnTheLastAveraged) {
  w.begin(3, 2);
  for (int i = 0; i < 3; ++i) CHECK_FALSE(w.accumulate(sample(0, 99999, 0)));  // settling: ignored
  CHECK_FALSE(w.accumulate(sample(1000, 1000, 10)));
  CHECK_TRUE(w.accumulate(sample(2000, 3000, 20)));
  CHECK_EQUAL(1500, w.result().pattern.v[0]);
  CHECK_EQUAL(kUnormHalf, w.result().pattern.v[1]);
  CHECK_EQUAL(2000u, w.result().merit_milli);
  CHECK_EQUAL(15, w.result().mz_mNm);
}

TEST(MeasurementWindow, PatternAndMeritRoundToNearestMzTruncatesTowardsZero) {
  w.begin(0, 2);
  CHECK_FALSE(w.accumulate(sample(1, 1, -1)));
  CHECK_TRUE(w.accumulate(sample(2, 2, -2)));
  CHECK_EQUAL(2, w.result().pattern.v[0]);  // 1.5 -> 2
  CHECK_EQUAL(2u, w.result().merit_milli);
  CHECK_EQUAL(-1, w.result().mz_mNm);       // -1.5 -> -1
}

TEST(MeasurementWindow, BeginStartsAFreshWindow) {
  w.begin(0, 2);
  CHECK_FALSE(w.accumulate(sample(30000, 30000, 0)));
  w.begin(0, 1);
  CHECK_TRUE(w.accumulate(sample(100, 100, 0)));
  CHECK_EQUAL(100, w.result().pattern.v[0]);
  CHECK_EQUAL(100u, w.result().merit_milli);
}

TEST(MeasurementWindow, AVetoedAveragedSampleMarksTheWindowUntilTheNextBegin) {
  Percept vetoed = sample(1000, 1000, 0);
  vetoed.learning_vetoed = true;
  w.begin(1, 2);
  CHECK_FALSE(w.accumulate(vetoed));  // settling: not part of the measurement
  CHECK_FALSE(w.vetoed());
  CHECK_FALSE(w.accumulate(sample(1000, 1000, 0)));
  CHECK_TRUE(w.accumulate(vetoed));
  CHECK_TRUE(w.vetoed());
  w.begin(0, 1);
  CHECK_FALSE(w.vetoed());
  CHECK_TRUE(w.accumulate(sample(1000, 1000, 0)));
  CHECK_FALSE(w.vetoed());
}

TEST(MeasurementWindow, SixtyFourFullScaleSamplesDoNotOverflow) {
  w.begin(0, MeasurementWindow::kMaxAverageSamples);
  Percept p = sample(kUnormOne, 0xFFFFFFFFu, 0);
  for (int i = 0; i < MeasurementWindow::kMaxAverageSamples - 1; ++i) CHECK_FALSE(w.accumulate(p));
  CHECK_TRUE(w.accumulate(p));
  CHECK_EQUAL(kUnormOne, w.result().pattern.v[0]);
  CHECK_EQUAL(0xFFFFFFFFu, w.result().merit_milli);
}

TEST(MeasurementWindow, TheGuardFlagHoldsUntilCleared) {
  CHECK_FALSE(w.guard_hit());
  w.note_guard(sample(0, 14999, 0), 15000);
  CHECK_FALSE(w.guard_hit());
  w.note_guard(sample(0, 15000, 0), 15000);
  w.note_guard(sample(0, 0, 0), 15000);
  w.begin(0, 1);  // a new window does not clear it
  CHECK_TRUE(w.guard_hit());
  w.clear_guard();
  CHECK_FALSE(w.guard_hit());
}

TEST(MeasurementWindow, AnAverageOfZeroIsAContractViolation) {
  test::expect_contract_violation();
  w.begin(0, 0);
  FAIL("begin accepted average_samples = 0");
}

TEST(MeasurementWindow, AnAverageOverSixtyFourIsAContractViolation) {
  test::expect_contract_violation();
  w.begin(0, MeasurementWindow::kMaxAverageSamples + 1);
  FAIL("begin accepted average_samples = 65");
}
