// firmware/ft pipeline: the composed path from counts to the classifiers' vector, its faults and
// counters.
#include <cmath>
#include <limits>

#include "ft/pipeline.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft;

namespace {

constexpr float kCountsPerN = 1000.0f;
constexpr float kCountsPerNm = 100000.0f;

FtConfig plain_config() {
  FtConfig c;
  c.calibration = diagonal_calibration(kCountsPerN, kCountsPerNm);
  c.tare.at_startup = false;
  for (float& f : c.filter.cutoff_hz) f = 0.0f;
  c.health.stuck_window = 0;
  return c;
}

RawGaugeSample sample_of(float fx, float fy, float fz, float mx, float my, float mz, std::uint64_t t = 0) {
  RawGaugeSample s;
  Wrench w;
  w.fx = fx; w.fy = fy; w.fz = fz; w.mx = mx; w.my = my; w.mz = mz;
  const Status st = gauge_counts_for_wrench(diagonal_calibration(kCountsPerN, kCountsPerNm), w, s);
  CHECK_TRUE(ok(st));
  s.timestamp_us = t;
  return s;
}

}  // namespace

TEST_GROUP(Pipeline) {
  FtPipeline p;
  void setup() override { CHECK_TRUE(ok(p.configure(plain_config()))); }
};

TEST(Pipeline, ZeroWrenchNormalisesToOneHalf) {
  const FtOutput out = p.process(sample_of(0, 0, 0, 0, 0, 0, 5));
  CHECK_TRUE(out.valid);
  CHECK_TRUE(out.fault == FtFault::kNone);
  CHECK_EQUAL(5u, out.wrench.timestamp_us);
  for (Unorm u : out.normalised) CHECK_EQUAL(kUnormHalf, u);
  DOUBLES_EQUAL(0.0, out.merit, 0.0);
}

TEST(Pipeline, NormalisesAgainstFullScaleAndClips) {
  FtConfig c = plain_config();
  c.normalisation.full_scale[0] = 20.0f;   // fx full scale 20 N
  c.normalisation.full_scale[5] = 1.0f;    // mz full scale 1 N·m
  c.overload.limit[0] = 100.0f;
  CHECK_TRUE(ok(p.configure(c)));
  // fx = 10 N of 20 -> 0.75; fy = -40 N of 40 -> 0; mz = 0.25 N·m of 1 -> 0.625; fz 39 N of 40 -> 0.9875.
  const FtOutput out = p.process(sample_of(10, -39.99f, 39, 0, 0, 0.25f));
  CHECK_TRUE(out.valid);
  CHECK_EQUAL(unorm_from_float(0.75f), out.normalised[0]);
  CHECK_TRUE(std::abs(static_cast<int>(out.normalised[1]) - static_cast<int>(unorm_from_float(0.5f - 0.5f * 39.99f / 40.0f))) <= 1);
  CHECK_EQUAL(unorm_from_float(0.5f + 0.5f * 39.0f / 40.0f), out.normalised[2]);
  CHECK_EQUAL(unorm_from_float(0.625f), out.normalised[5]);
  // Beyond full scale (but within the limit) clips to 1.
  const FtOutput over = p.process(sample_of(50, 0, 0, 0, 0, 0));
  CHECK_TRUE(over.valid);
  CHECK_EQUAL(kUnormOne, over.normalised[0]);
}

TEST(Pipeline, MeritFigureIsSeedEquationTwoWithSOfOneHundred) {
  const FtOutput out = p.process(sample_of(3, 4, 0, 0.1f, 0, 0.2f));
  // sqrt(9 + 16 + 100 (0.01 + 0.04)) = sqrt(30)
  DOUBLES_EQUAL(std::sqrt(30.0), out.merit, 1e-4);
  DOUBLES_EQUAL(std::sqrt(30.0), merit_figure(to_vec6(out.wrench)), 1e-4);
  // In N·dm with S = 1 the paper gets the same number: moments 1 and 2 N·dm.
  DOUBLES_EQUAL(std::sqrt(9.0 + 16.0 + 1.0 + 4.0), out.merit, 1e-4);
}

TEST(Pipeline, ForceOverLimitFaultsInTheSameSample) {
  const FtOutput under = p.process(sample_of(0, 0, 39.9f, 0, 0, 0));
  CHECK_TRUE(under.valid);
  const FtOutput over = p.process(sample_of(0, 0, 40.5f, 0, 0, 0));
  CHECK_FALSE(over.valid);
  CHECK_TRUE(over.fault == FtFault::kForceLimit);
  for (Unorm u : over.normalised) CHECK_EQUAL(kUnormHalf, u);
  DOUBLES_EQUAL(40.5, over.wrench.fz, 1e-3);  // the offending value is reported (unfiltered)
  CHECK_EQUAL(1u, p.counters().faults[static_cast<int>(FtFault::kForceLimit)]);
}

TEST(Pipeline, TorqueOverTwentyNewtonDecimetresFaults) {
  const FtOutput out = p.process(sample_of(0, 0, 0, 0, -2.1f, 0));
  CHECK_TRUE(out.fault == FtFault::kTorqueLimit);
  CHECK_FALSE(out.valid);
}

TEST(Pipeline, OverloadIsJudgedBeforeTheFilterSoItIsNotDelayed) {
  FtConfig c = plain_config();
  for (float& f : c.filter.cutoff_hz) f = 5.0f;  // heavy smoothing
  CHECK_TRUE(ok(p.configure(c)));
  for (int k = 0; k < 10; ++k) CHECK_TRUE(p.process(sample_of(0, 0, 0, 0, 0, 0)).valid);
  const FtOutput step = p.process(sample_of(60, 0, 0, 0, 0, 0));
  CHECK_TRUE(step.fault == FtFault::kForceLimit);
}

TEST(Pipeline, SaturatedGaugeFaults) {
  RawGaugeSample s = sample_of(0, 0, 0, 0, 0, 0);
  s.counts[3] = 8388607;  // the 24-bit rail
  const FtOutput out = p.process(s);
  CHECK_FALSE(out.valid);
  CHECK_TRUE((out.fault_mask & fault_bit(FtFault::kGaugeSaturated)) != 0);
}

TEST(Pipeline, CountsBeyondTheConverterAreOutOfRange) {
  RawGaugeSample s = sample_of(0, 0, 0, 0, 0, 0);
  s.counts[0] = 9000000;
  const FtOutput out = p.process(s);
  CHECK_TRUE(out.fault == FtFault::kOutOfRange);
}

TEST(Pipeline, NonFiniteOrHugeWrenchFromAHostSourceFaults) {
  Wrench w;
  w.fy = std::numeric_limits<float>::quiet_NaN();
  CHECK_TRUE(p.process_wrench(w).fault == FtFault::kNonFinite);
  Wrench huge;
  huge.mz = 1e6f;
  CHECK_TRUE(p.process_wrench(huge).fault == FtFault::kOutOfRange);
  Wrench fine;
  fine.fx = 1.0f;
  const FtOutput out = p.process_wrench(fine);
  CHECK_TRUE(out.valid);
  DOUBLES_EQUAL(1.0, out.wrench.fx, 1e-6);
  CHECK_EQUAL(1u, p.counters().faults[static_cast<int>(FtFault::kNonFinite)]);
  CHECK_EQUAL(1u, p.counters().faults[static_cast<int>(FtFault::kOutOfRange)]);
}

TEST(Pipeline, StuckChannelFaultsAtTheEndOfTheWindowAndClears) {
  FtConfig c = plain_config();
  c.health.stuck_window = 50;
  c.health.stuck_noise = 2.0f;
  CHECK_TRUE(ok(p.configure(c)));
  RawGaugeSample s = sample_of(0, 0, 0, 0, 0, 0);
  // All channels move by 5 counts except channel 2 which moves by 1 count (within noise).
  FtOutput out;
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < 6; ++i) s.counts[i] = (k % 2) * (i == 2 ? 1 : 5);
    out = p.process(s);
  }
  CHECK_TRUE(out.fault == FtFault::kStuckSignal);
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < 6; ++i) s.counts[i] = (k % 2) * 5;
    out = p.process(s);
  }
  CHECK_TRUE(out.valid);
}

TEST(Pipeline, DeviceStatusBitsInTheMaskFault) {
  FtConfig c = plain_config();
  c.health.device_status_fault_mask = 1u << 12;  // ADS131M06 CRC_ERR
  CHECK_TRUE(ok(p.configure(c)));
  RawGaugeSample s = sample_of(0, 0, 0, 0, 0, 0);
  s.device_status = 0x0500;  // ordinary status: WLENGTH and RESET bits, not in the mask
  CHECK_TRUE(p.process(s).valid);
  s.device_status = 0x1500;
  CHECK_TRUE(p.process(s).fault == FtFault::kDeviceStatus);
}

TEST(Pipeline, ChannelMismatchAndUncalibratedAreFaults) {
  RawGaugeSample s = sample_of(0, 0, 0, 0, 0, 0);
  s.channels = 7;
  CHECK_TRUE(p.process(s).fault == FtFault::kChannelMismatch);
  s.channels = 200;
  CHECK_TRUE(p.process(s).fault == FtFault::kChannelMismatch);
  FtPipeline fresh;
  CHECK_TRUE(fresh.process(sample_of(0, 0, 0, 0, 0, 0)).fault == FtFault::kNotCalibrated);
  CHECK_TRUE(fresh.request_tare() == Status::kNotSupported);
}

TEST(Pipeline, AFaultedSampleLeavesNoTraceInTheFilter) {
  FtConfig c = plain_config();
  for (float& f : c.filter.cutoff_hz) f = 20.0f;
  FtPipeline a, b;
  CHECK_TRUE(ok(a.configure(c)));
  CHECK_TRUE(ok(b.configure(c)));
  for (int k = 0; k < 20; ++k) {
    const RawGaugeSample s = sample_of(static_cast<float>(k % 5), 1, 2, 0, 0, 0);
    (void)a.process(s);
    (void)b.process(s);
    if (k == 10) {
      RawGaugeSample bad = s;
      bad.counts[0] = 8388607;
      CHECK_FALSE(a.process(bad).valid);  // only a sees the faulted sample
    }
  }
  const FtOutput oa = a.process(sample_of(1, 1, 1, 0, 0, 0));
  const FtOutput ob = b.process(sample_of(1, 1, 1, 0, 0, 0));
  DOUBLES_EQUAL(ob.wrench.fx, oa.wrench.fx, 0.0);
  DOUBLES_EQUAL(ob.wrench.fz, oa.wrench.fz, 0.0);
}

TEST(Pipeline, StartupTareMakesOutputsValidOnlyOnceTared) {
  FtConfig c = plain_config();
  c.tare.at_startup = true;
  c.tare.window_samples = 8;
  CHECK_TRUE(ok(p.configure(c)));
  for (int k = 0; k < 7; ++k) CHECK_FALSE(p.process(sample_of(1.5f, 0, -3, 0, 0, 0)).valid);
  const FtOutput tared = p.process(sample_of(1.5f, 0, -3, 0, 0, 0));
  CHECK_TRUE(tared.valid);
  DOUBLES_EQUAL(0.0, tared.wrench.fx, 1e-5);
  DOUBLES_EQUAL(0.0, tared.wrench.fz, 1e-5);
  CHECK_EQUAL(1u, p.counters().tares);
  DOUBLES_EQUAL(2.0, p.process(sample_of(3.5f, 0, -3, 0, 0, 0)).wrench.fx, 1e-5);
}

TEST(Pipeline, TareRequestRefusedWhileTheRobotMoves) {
  p.set_robot_state(true, false);
  CHECK_TRUE(p.request_tare() == Status::kRefused);
  CHECK_TRUE(p.tare().refusal() == TareRefusal::kMoving);
  CHECK_EQUAL(1u, p.counters().tare_refusals);
  p.set_robot_state(false, false);
  CHECK_TRUE(ok(p.request_tare()));
}

TEST(Pipeline, TareRequestRefusedWhileTheWrenchShowsContact) {
  FtConfig c = plain_config();
  c.tare.at_startup = true;
  c.tare.window_samples = 4;
  CHECK_TRUE(ok(p.configure(c)));
  for (int k = 0; k < 4; ++k) (void)p.process(sample_of(0, 0, 0, 0, 0, 0));
  CHECK_EQUAL(1u, p.counters().tares);
  (void)p.process(sample_of(0, 0, -6.0f, 0, 0, 0));  // pressing on a part, the robot says nothing
  CHECK_TRUE(p.request_tare() == Status::kRefused);
  CHECK_TRUE(p.tare().refusal() == TareRefusal::kInContact);
  (void)p.process(sample_of(0, 0, 0, 0, 0, 0));
  CHECK_TRUE(ok(p.request_tare()));
}

TEST(Pipeline, GravityCompensationFollowsTheRobotAndTareKeepsIt) {
  FtConfig c = plain_config();
  c.tool_load.mass_kg = 1.0f;
  c.tool_load.com_m[2] = 0.05f;
  c.tool_load.gravity_from_robot = true;
  CHECK_TRUE(ok(p.configure(c)));
  // Sensor upright: the tool hangs along -z and loads fz = -9.80665 N. Bias of the sensor 2 N on fx.
  const float g = kStandardGravity;
  CHECK_TRUE(p.process(sample_of(2.0f, 0, -g, 0, 0, 0)).valid);
  CHECK_TRUE(ok(p.request_tare()));
  for (int k = 0; k < 256; ++k) (void)p.process(sample_of(2.0f, 0, -g, 0, 0, 0));
  CHECK_EQUAL(1u, p.counters().tares);
  // Tilt the sensor so gravity is along sensor +x: the tool's load moves to fx and my.
  CHECK_TRUE(ok(p.set_gravity_direction(1, 0, 0)));
  // Reads: bias 2 N + tool load f = (g, 0, 0), m = c x f = (0, 0, 0.05) x (g, 0, 0) = (0, 0.05 g, 0).
  const FtOutput out = p.process(sample_of(2.0f + g, 0, 0, 0, 0.05f * g, 0));
  CHECK_TRUE(out.valid);
  DOUBLES_EQUAL(0.0, out.wrench.fx, 2e-3);
  DOUBLES_EQUAL(0.0, out.wrench.fz, 2e-3);
  DOUBLES_EQUAL(0.0, out.wrench.my, 2e-5);
}

TEST(Pipeline, ConfigureNamesTheStageItRefusesAndKeepsTheOld) {
  FtConfig bad = plain_config();
  bad.filter.cutoff_hz[2] = 600.0f;  // > fs/3 at 1 kHz
  CHECK_TRUE(p.configure(bad) == Status::kInvalidArgument);
  CHECK_TRUE(p.config_error() == FtConfigError::kFilter);
  CHECK_TRUE(p.configured());
  FtConfig bad_cal = plain_config();
  bad_cal.calibration.matrix[4][4] = 0.0f;
  CHECK_TRUE(p.configure(bad_cal) == Status::kInvalidArgument);
  CHECK_TRUE(p.config_error() == FtConfigError::kCalibration);
  CHECK_TRUE(p.calibration_check() == CalibrationCheck::kRankDeficient);
  FtConfig bad_limit = plain_config();
  bad_limit.overload.limit[3] = 0.0f;
  CHECK_TRUE(p.configure(bad_limit) == Status::kInvalidArgument);
  CHECK_TRUE(p.config_error() == FtConfigError::kOverload);
  // Still the old pipeline.
  CHECK_TRUE(p.process(sample_of(1, 0, 0, 0, 0, 0)).valid);
}
