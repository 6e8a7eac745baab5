// firmware/ft/filter.hpp — a second-order Butterworth low-pass (one biquad) per wrench axis.
//
// Coefficients come from the bilinear transform with the cutoff pre-warped, computed once at
// configure() (or on the host and handed in): with K = tan(pi fc / fs) and Q = 1/sqrt(2),
//   b0 = K^2 / (1 + K/Q + K^2), b1 = 2 b0, b2 = b0,
//   a1 = 2 (K^2 - 1) / (1 + K/Q + K^2), a2 = (1 - K/Q + K^2) / (1 + K/Q + K^2),
// so |H(e^jw)|^2 = 1 / (1 + (tan(w/2) / tan(wc/2))^4): unity gain at DC, -3 dB at fc.
// Valid cutoffs: 1 Hz <= fc <= fs / 3; a cutoff of 0 passes that axis through unfiltered.
// Form: direct form II transposed, float state (2 values an axis).
// Cost: apply() is 6 x (5 multiplies, 4 adds); configure() six tanf(). No allocation.
#pragma once

#include "ft/ft_types.hpp"
#include "platform/status.hpp"

namespace ftskill::ft {

struct BiquadCoefficients {
  float b0 = 1.0f, b1 = 0.0f, b2 = 0.0f;  // numerator
  float a1 = 0.0f, a2 = 0.0f;             // denominator (a0 = 1)
};

constexpr float kMinCutoffHz = 1.0f;

// The Butterworth low-pass above; kInvalidArgument unless fs > 0 and 1 Hz <= fc <= fs / 3 (both finite).
[[nodiscard]] Result<BiquadCoefficients> butterworth_lowpass(float cutoff_hz, float sample_rate_hz);

struct FilterConfig {
  float sample_rate_hz = 1000.0f;
  float cutoff_hz[kAxes] = {100.0f, 100.0f, 100.0f, 100.0f, 100.0f, 100.0f};  // 0: no filtering
};

class WrenchFilter {
 public:
  // All axes validated before any is changed; kInvalidArgument keeps the previous filter.
  [[nodiscard]] Status configure(const FilterConfig& config);
  // Set the state so that a constant input `steady` gives `steady` out from the next sample on
  // (used after a tare so the bias step does not ring through). O(6).
  void reset(const Vec6& steady);
  // One sample through every axis. O(6 biquads).
  Vec6 apply(const Vec6& x) {
    Vec6 y;
    for (int i = 0; i < kAxes; ++i) {
      const BiquadCoefficients& c = coeff_[i];
      const float out = c.b0 * x(i) + s1_[i];
      s1_[i] = c.b1 * x(i) - c.a1 * out + s2_[i];
      s2_[i] = c.b2 * x(i) - c.a2 * out;
      y(i) = out;
    }
    return y;
  }
  const BiquadCoefficients& coefficients(int axis) const { return coeff_[axis]; }

 private:
  BiquadCoefficients coeff_[kAxes]{};
  float s1_[kAxes] = {};
  float s2_[kAxes] = {};
};

}  // namespace ftskill::ft
