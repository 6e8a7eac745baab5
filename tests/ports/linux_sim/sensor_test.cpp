// The simulated F/T front end: raw counts that the F/T module's calibration turns back into the
// wrench, noise with the configured spread, quantisation, determinism, sample timing.
#include <cmath>
#include <stdexcept>

#include "ft/calibration.hpp"
#include "host/host_clock.hpp"
#include "sim/sim_ft_front_end.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill;
using namespace ftskill::sim;

namespace {
// Press a square peg onto the +y chamfer so the wrench has several non-zero components.
void press(Cell& cell) {
  cell.reset({0.3, 0.8, 0.3});
  for (int i = 0; i < 150 && cell.contact_wrench().fz < 10.0f; ++i) {
    cell.command_increment(0, 0, -0.1e-3, 0);
    cell.settle();
  }
}
}  // namespace

// MuJoCo's XML compiler keeps process-wide caches allocated with new on the first load;
// they are not leaks of ours, so the new/delete leak check is off around these tests.
TEST_GROUP(SimFtFrontEnd) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(SimFtFrontEnd, CalibratedCountsGiveBackTheMeasuredWrench) {
  Cell cell(SceneParams{});
  press(cell);
  host::SimulatedClock clock;
  SensorModelConfig cfg;
  SimFtFrontEnd fe(cell, clock, cfg);
  RawGaugeSample s;
  CHECK(fe.data_ready());
  CHECK(ok(fe.read(s)));
  CHECK_EQUAL(6, s.channels);
  ft::Calibration cal;
  CHECK(ok(cal.configure(cfg.calibration)));
  const ft::Vec6 w = cal.apply(s.counts);
  const Wrench truth = fe.measured_wrench();
  CHECK(truth.fz > 10.0f);
  DOUBLES_EQUAL(truth.fx, w(0), 0.03);  // a few counts of 0.01 N
  DOUBLES_EQUAL(truth.fy, w(1), 0.03);
  DOUBLES_EQUAL(truth.fz, w(2), 0.03);
  DOUBLES_EQUAL(truth.mx, w(3), 0.0015);
  DOUBLES_EQUAL(truth.my, w(4), 0.0015);
  DOUBLES_EQUAL(truth.mz, w(5), 0.0015);
}

TEST(SimFtFrontEnd, ToolLoadIsThePegsWeightInTheSensorFrame) {
  SceneParams p;
  Cell cell(p);
  cell.reset({0, 0, 0});  // in free space
  host::SimulatedClock clock;
  SimFtFrontEnd fe(cell, clock, SensorModelConfig{});
  const Wrench w = fe.measured_wrench();
  DOUBLES_EQUAL(-peg_mass_kg(p) * 9.80665, w.fz, 1e-4);
  DOUBLES_EQUAL(0.0, w.fx, 1e-6);
  DOUBLES_EQUAL(0.0, w.mx, 1e-6);
}

TEST(SimFtFrontEnd, NoiseHasTheConfiguredSpreadAndIsReproducible) {
  Cell cell(SceneParams{});
  cell.reset({0, 0, 0});
  host::SimulatedClock clock_a, clock_b;
  SensorModelConfig cfg;
  cfg.noise_counts = 5.0;
  cfg.seed = 42;
  SimFtFrontEnd a(cell, clock_a, cfg), b(cell, clock_b, cfg);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  RawGaugeSample sa, sb, quiet;
  SensorModelConfig no_noise;
  host::SimulatedClock clock_q;
  SimFtFrontEnd q(cell, clock_q, no_noise);
  CHECK(ok(q.read(quiet)));
  for (int i = 0; i < n; ++i) {
    clock_a.advance_by_us(1000);
    clock_b.advance_by_us(1000);
    CHECK(ok(a.read(sa)));
    CHECK(ok(b.read(sb)));
    for (int k = 0; k < 6; ++k) CHECK_EQUAL(sa.counts[k], sb.counts[k]);
    const double e = sa.counts[2] - quiet.counts[2];
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  DOUBLES_EQUAL(0.0, mean, 0.5);
  DOUBLES_EQUAL(5.0, sd, 0.4);
}

TEST(SimFtFrontEnd, QuantisationGivesMultiplesOfTheStep) {
  Cell cell(SceneParams{});
  press(cell);
  host::SimulatedClock clock;
  SensorModelConfig cfg;
  cfg.quantisation_counts = 16;
  SimFtFrontEnd fe(cell, clock, cfg);
  RawGaugeSample s;
  CHECK(ok(fe.read(s)));
  for (int k = 0; k < 6; ++k) CHECK_EQUAL(0, s.counts[k] % 16);
}

TEST(SimFtFrontEnd, DeliversOneSampleAPeriodWithRisingSequence) {
  Cell cell(SceneParams{});
  cell.reset({0, 0, 0});
  host::SimulatedClock clock;
  SensorModelConfig cfg;
  cfg.period_us = 500;
  SimFtFrontEnd fe(cell, clock, cfg);
  RawGaugeSample s;
  CHECK(ok(fe.read(s)));
  CHECK_EQUAL(1u, s.sequence);
  CHECK_FALSE(fe.data_ready());
  CHECK(fe.read(s) == Status::kEmpty);
  clock.advance_by_us(500);
  CHECK(fe.data_ready());
  CHECK(ok(fe.read(s)));
  CHECK_EQUAL(2u, s.sequence);
  CHECK_EQUAL(500u, s.timestamp_us);
}

TEST(SimFtFrontEnd, RejectsAnInvalidModelNamingTheField) {
  Cell cell(SceneParams{});
  host::SimulatedClock clock;
  SensorModelConfig cfg;
  cfg.quantisation_counts = 0;
  try {
    SimFtFrontEnd fe(cell, clock, cfg);
    FAIL("accepted quantisation 0");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("quantisation_counts") != std::string::npos);
  }
  cfg = SensorModelConfig{};
  cfg.calibration.channels = 3;
  CHECK_THROWS(std::invalid_argument, SimFtFrontEnd(cell, clock, cfg));
}
