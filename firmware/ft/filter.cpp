#include "ft/filter.hpp"

#include <cmath>

namespace ftskill::ft {
namespace {

// tan(x) for 0 <= x <= pi/3 from Lambert's continued fraction, evaluated bottom-up in double with
// + - * / only: IEEE-754 rounds each of those the same on every target, so the host and the board
// get the same coefficients bit for bit (the C libraries' tanf differ in the last bit). 14 levels
// leave an error below 1e-16 at pi/3.
double portable_tan(double x) {
  const double x2 = x * x;
  double d = 29.0;
  for (int k = 13; k >= 1; --k) d = static_cast<double>(2 * k - 1) - x2 / d;
  return x / d;
}

}  // namespace

Result<BiquadCoefficients> butterworth_lowpass(float cutoff_hz, float sample_rate_hz) {
  if (!std::isfinite(cutoff_hz) || !std::isfinite(sample_rate_hz) || !(sample_rate_hz > 0.0f)) {
    return Status::kInvalidArgument;
  }
  if (cutoff_hz < kMinCutoffHz || cutoff_hz > sample_rate_hz / 3.0f) return Status::kInvalidArgument;
  constexpr float kPi = 3.14159265358979f;
  constexpr float kInvQ = 1.41421356237310f;  // 1/Q with Q = 1/sqrt(2)
  const float k = static_cast<float>(portable_tan(static_cast<double>(kPi * cutoff_hz / sample_rate_hz)));
  const float k2 = k * k;
  const float norm = 1.0f / (1.0f + k * kInvQ + k2);
  BiquadCoefficients c;
  c.b0 = k2 * norm;
  c.b1 = 2.0f * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0f * (k2 - 1.0f) * norm;
  c.a2 = (1.0f - k * kInvQ + k2) * norm;
  return c;
}

Status WrenchFilter::configure(const FilterConfig& config) {
  BiquadCoefficients next[kAxes];
  for (int i = 0; i < kAxes; ++i) {
    if (config.cutoff_hz[i] == 0.0f) {
      next[i] = BiquadCoefficients{};
      continue;
    }
    const Result<BiquadCoefficients> c = butterworth_lowpass(config.cutoff_hz[i], config.sample_rate_hz);
    if (!c.ok()) return c.status();
    next[i] = c.value();
  }
  for (int i = 0; i < kAxes; ++i) coeff_[i] = next[i];
  reset(Vec6::Zero());
  return Status::kOk;
}

void WrenchFilter::reset(const Vec6& steady) {
  // DF-II transposed in steady state with input = output = v: s2 = (b2 - a2) v, s1 = v - b0 v.
  for (int i = 0; i < kAxes; ++i) {
    const BiquadCoefficients& c = coeff_[i];
    const float v = steady(i);
    s2_[i] = (c.b2 - c.a2) * v;
    s1_[i] = v - c.b0 * v;
  }
}

}  // namespace ftskill::ft
