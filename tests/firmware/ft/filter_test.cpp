// firmware/ft low-pass: the biquad's measured steady-state gain against the analytic response of
// the bilinear-transformed Butterworth, |H|^2 = 1 / (1 + (tan(w/2) / tan(wc/2))^4).
#include <cmath>

#include "ft/filter.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft;

namespace {

constexpr double kPi = 3.14159265358979323846;

double analytic_gain(double f, double fc, double fs) {
  const double r = std::tan(kPi * f / fs) / std::tan(kPi * fc / fs);
  return 1.0 / std::sqrt(1.0 + r * r * r * r);
}

// Drive axis `axis` with a unit sine at f, let it settle, measure the output amplitude by
// correlation with sine and cosine over whole periods.
double measured_gain(WrenchFilter& filter, int axis, double f, double fs) {
  const int settle = static_cast<int>(fs);  // one second
  const int periods = 20;
  const int n = static_cast<int>(std::round(periods * fs / f));
  double s = 0, c = 0;
  for (int k = 0; k < settle + n; ++k) {
    const double phase = 2 * kPi * f * k / fs;
    Vec6 x = Vec6::Zero();
    x(axis) = static_cast<float>(std::sin(phase));
    const Vec6 y = filter.apply(x);
    if (k >= settle) {
      s += y(axis) * std::sin(phase);
      c += y(axis) * std::cos(phase);
    }
  }
  return 2.0 * std::sqrt(s * s + c * c) / n;
}

}  // namespace

TEST_GROUP(Filter) {};

TEST(Filter, FrequencyResponseMatchesTheAnalyticButterworth) {
  const double fs = 1000.0, fc = 50.0;
  FilterConfig cfg;
  cfg.sample_rate_hz = static_cast<float>(fs);
  for (float& v : cfg.cutoff_hz) v = static_cast<float>(fc);
  const double freqs[] = {5.0, 20.0, 50.0, 80.0, 150.0, 300.0};
  for (double f : freqs) {
    WrenchFilter filter;
    CHECK_TRUE(ok(filter.configure(cfg)));
    const double g = measured_gain(filter, 2, f, fs);
    DOUBLES_EQUAL(analytic_gain(f, fc, fs), g, 0.01);
  }
}

TEST(Filter, CutoffIsMinusThreeDecibelsAtEightKilohertz) {
  FilterConfig cfg;
  cfg.sample_rate_hz = 8000.0f;
  for (float& v : cfg.cutoff_hz) v = 400.0f;
  WrenchFilter filter;
  CHECK_TRUE(ok(filter.configure(cfg)));
  DOUBLES_EQUAL(1.0 / std::sqrt(2.0), measured_gain(filter, 4, 400.0, 8000.0), 0.01);
}

TEST(Filter, UnityGainAtDc) {
  const Result<BiquadCoefficients> r = butterworth_lowpass(10.0f, 1000.0f);
  CHECK_TRUE(r.ok());
  const BiquadCoefficients& c = r.value();
  DOUBLES_EQUAL(1.0, (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2), 1e-4);
}

TEST(Filter, RefusesCutoffsOutsideOneHertzToAThirdOfTheRate) {
  CHECK_TRUE(butterworth_lowpass(0.5f, 1000.0f).status() == Status::kInvalidArgument);
  CHECK_TRUE(butterworth_lowpass(334.0f, 1000.0f).status() == Status::kInvalidArgument);
  CHECK_TRUE(butterworth_lowpass(333.0f, 1000.0f).ok());
  CHECK_TRUE(butterworth_lowpass(1.0f, 1000.0f).ok());
  CHECK_TRUE(butterworth_lowpass(10.0f, 0.0f).status() == Status::kInvalidArgument);
  CHECK_TRUE(butterworth_lowpass(NAN, 1000.0f).status() == Status::kInvalidArgument);
  FilterConfig cfg;
  cfg.cutoff_hz[3] = 900.0f;
  WrenchFilter filter;
  CHECK_TRUE(filter.configure(cfg) == Status::kInvalidArgument);
}

TEST(Filter, ZeroCutoffPassesTheAxisThrough) {
  FilterConfig cfg;
  cfg.cutoff_hz[1] = 0.0f;
  WrenchFilter filter;
  CHECK_TRUE(ok(filter.configure(cfg)));
  Vec6 x;
  x << 1, 2, 3, 4, 5, 6;
  const Vec6 y = filter.apply(x);
  DOUBLES_EQUAL(2.0, y(1), 0.0);
  CHECK_TRUE(y(0) < 1.0f);  // the filtered axis lags
}

TEST(Filter, ResetToSteadyStateGivesNoTransient) {
  WrenchFilter filter;
  CHECK_TRUE(ok(filter.configure(FilterConfig{})));
  Vec6 v;
  v << 3, -1, 20, 0.5f, -0.2f, 0.1f;
  filter.reset(v);
  for (int k = 0; k < 50; ++k) {
    const Vec6 y = filter.apply(v);
    for (int i = 0; i < 6; ++i) DOUBLES_EQUAL(v(i), y(i), 1e-5 * (1 + std::fabs(v(i))));
  }
}
