// firmware/ft calibration: counts -> wrench against hand-computed products, validation refusals,
// and the inverse calibration round trip.
#include <cmath>
#include <limits>

#include "ft/calibration.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft;

namespace {

// A plausible non-diagonal 6 x 6 sheet: forces ~1e-4 N/count, torques ~1e-6 N·m/count, with
// cross-talk, like a real transducer's.
CalibrationConfig sheet6() {
  CalibrationConfig c;
  c.channels = 6;
  const float m[6][6] = {{1.0e-4f, 2.0e-6f, -1.0e-6f, 0.0f, 3.0e-6f, 0.0f},
                         {-2.0e-6f, 1.1e-4f, 0.0f, 1.0e-6f, 0.0f, 0.0f},
                         {0.0f, 1.0e-6f, 3.0e-4f, 0.0f, 0.0f, 2.0e-6f},
                         {0.0f, 0.0f, 1.0e-8f, 5.0e-6f, 1.0e-7f, 0.0f},
                         {1.0e-8f, 0.0f, 0.0f, -1.0e-7f, 5.5e-6f, 0.0f},
                         {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 4.0e-6f}};
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) c.matrix[r][k] = m[r][k];
  const float off[6] = {120.0f, -340.0f, 15.0f, 7.0f, -2.0f, 1000.0f};
  for (int k = 0; k < 6; ++k) c.offsets[k] = off[k];
  return c;
}

}  // namespace

TEST_GROUP(Calibration) {};

TEST(Calibration, AppliesMatrixToCountsMinusOffsets) {
  const CalibrationConfig c = sheet6();
  Calibration cal;
  CHECK_TRUE(ok(cal.configure(c)));
  const std::int32_t counts[8] = {10120, -340, 1015, 7, 998, 1000, 0, 0};
  const Vec6 w = cal.apply(counts);
  // Independent evaluation in double.
  for (int r = 0; r < 6; ++r) {
    double e = 0;
    for (int k = 0; k < 6; ++k) e += static_cast<double>(c.matrix[r][k]) * (counts[k] - static_cast<double>(c.offsets[k]));
    DOUBLES_EQUAL(e, w(r), 1e-6 + 1e-5 * std::fabs(e));
  }
  // By hand: counts - offsets = (10000, 0, 1000, 0, 1000, 0); fx = 1 - 0.001 + 0.003.
  DOUBLES_EQUAL(1.002, w(0), 1e-5);
}

TEST(Calibration, EightChannelMatrixUsesAllChannels) {
  CalibrationConfig c;
  c.channels = 8;
  for (int r = 0; r < 6; ++r) c.matrix[r][r] = 1.0f;
  c.matrix[0][6] = 0.5f;
  c.matrix[5][7] = -2.0f;
  Calibration cal;
  CHECK_TRUE(ok(cal.configure(c)));
  const std::int32_t counts[8] = {1, 2, 3, 4, 5, 6, 10, 3};
  const Vec6 w = cal.apply(counts);
  DOUBLES_EQUAL(6.0, w(0), 1e-6);
  DOUBLES_EQUAL(0.0, w(5), 1e-6);
  DOUBLES_EQUAL(4.0, w(3), 1e-6);
}

TEST(Calibration, RefusesNonFiniteEntryAndKeepsThePreviousOne) {
  Calibration cal;
  CHECK_TRUE(ok(cal.configure(sheet6())));
  CalibrationConfig bad = sheet6();
  bad.matrix[2][3] = std::numeric_limits<float>::quiet_NaN();
  CHECK_TRUE(cal.configure(bad) == Status::kInvalidArgument);
  CHECK_TRUE(cal.last_check() == CalibrationCheck::kNonFinite);
  CHECK_TRUE(cal.configured());
  DOUBLES_EQUAL(1.0e-4, cal.config().matrix[0][0], 1e-9);
  CalibrationConfig bad_offset = sheet6();
  bad_offset.offsets[4] = std::numeric_limits<float>::infinity();
  CHECK_TRUE(check_calibration(bad_offset) == CalibrationCheck::kNonFinite);
}

TEST(Calibration, RefusesRankDeficientMatrix) {
  CalibrationConfig c = sheet6();
  for (int k = 0; k < 6; ++k) c.matrix[5][k] = 2.0f * c.matrix[1][k];  // mz row = 2 x fy row
  CHECK_TRUE(check_calibration(c) == CalibrationCheck::kRankDeficient);
  CalibrationConfig zero_row = sheet6();
  for (int k = 0; k < 6; ++k) zero_row.matrix[3][k] = 0.0f;
  CHECK_TRUE(check_calibration(zero_row) == CalibrationCheck::kRankDeficient);
}

TEST(Calibration, SmallButIndependentTorqueRowsAreFullRank) {
  // Torque rows five orders of magnitude below the force rows are normal; the check is relative.
  CHECK_TRUE(check_calibration(sheet6()) == CalibrationCheck::kOk);
}

TEST(Calibration, RefusesBadChannelCountAndStrayColumns) {
  CalibrationConfig c = sheet6();
  c.channels = 5;
  CHECK_TRUE(check_calibration(c) == CalibrationCheck::kBadChannelCount);
  c.channels = 9;
  CHECK_TRUE(check_calibration(c) == CalibrationCheck::kBadChannelCount);
  CalibrationConfig stray = sheet6();
  stray.matrix[0][7] = 1.0f;
  CHECK_TRUE(check_calibration(stray) == CalibrationCheck::kUnusedColumnSet);
}

TEST(Calibration, InverseCalibrationRoundTripsASquareSheet) {
  const CalibrationConfig c = sheet6();
  Calibration cal;
  CHECK_TRUE(ok(cal.configure(c)));
  Wrench w;
  w.fx = 12.5f; w.fy = -3.0f; w.fz = 30.0f; w.mx = 0.4f; w.my = -1.2f; w.mz = 0.05f;
  RawGaugeSample s;
  s.timestamp_us = 77;
  CHECK_TRUE(ok(gauge_counts_for_wrench(c, w, s)));
  CHECK_EQUAL(6, s.channels);
  CHECK_EQUAL(77u, s.timestamp_us);
  const Vec6 back = cal.apply(s.counts);
  // Rounding to whole counts costs at most half a count per channel.
  DOUBLES_EQUAL(w.fx, back(0), 1e-3);
  DOUBLES_EQUAL(w.fy, back(1), 1e-3);
  DOUBLES_EQUAL(w.fz, back(2), 1e-3);
  DOUBLES_EQUAL(w.mx, back(3), 1e-5);
  DOUBLES_EQUAL(w.my, back(4), 1e-5);
  DOUBLES_EQUAL(w.mz, back(5), 1e-5);
}

TEST(Calibration, InverseCalibrationOfEightChannelsIsMinimumNorm) {
  CalibrationConfig c;
  c.channels = 8;
  for (int r = 0; r < 6; ++r) c.matrix[r][r] = 1e-3f;
  c.matrix[0][6] = 1e-3f;  // channels 0 and 6 both see fx
  c.offsets[6] = 50.0f;
  Wrench w;
  w.fx = 2.0f;
  RawGaugeSample s;
  CHECK_TRUE(ok(gauge_counts_for_wrench(c, w, s)));
  CHECK_EQUAL(8, s.channels);
  // Minimum norm splits fx equally over the two channels: 1000 counts each, channel 6 plus offset.
  CHECK_EQUAL(1000, s.counts[0]);
  CHECK_EQUAL(1050, s.counts[6]);
  CHECK_EQUAL(0, s.counts[1]);
}

TEST(Calibration, InverseCalibrationRefusesBadInputs) {
  RawGaugeSample s;
  s.counts[0] = 42;
  CalibrationConfig singular;
  CHECK_TRUE(gauge_counts_for_wrench(singular, Wrench{}, s) == Status::kInvalidArgument);
  Wrench nan;
  nan.fz = std::numeric_limits<float>::quiet_NaN();
  CHECK_TRUE(gauge_counts_for_wrench(sheet6(), nan, s) == Status::kInvalidArgument);
  Wrench huge;
  huge.fz = 1e30f;
  CHECK_TRUE(gauge_counts_for_wrench(sheet6(), huge, s) == Status::kOutOfRange);
  CHECK_EQUAL(42, s.counts[0]);
}

TEST(Calibration, DiagonalCalibrationDividesByCountsPerUnit) {
  Calibration cal;
  CHECK_TRUE(ok(cal.configure(diagonal_calibration(1000000.0f, 1000000.0f))));
  const std::int32_t counts[8] = {1000000, -2000000, 500000, 1000000, 0, -250000, 0, 0};
  const Vec6 w = cal.apply(counts);
  DOUBLES_EQUAL(1.0, w(0), 1e-6);
  DOUBLES_EQUAL(-2.0, w(1), 1e-6);
  DOUBLES_EQUAL(-0.25, w(5), 1e-6);
  CHECK_TRUE(check_calibration(diagonal_calibration(0.0f, 1.0f)) != CalibrationCheck::kOk);
}
