// firmware/ft/normalise.hpp — the wrench as the classifiers see it, and the merit figure.
//
// Normalisation (seed 000 §4.2.2; docs/conventions.md, "Normalised wrench"): each component v
// against its full scale s > 0,
//   u = 0.5 + 0.5 v / s, clipped to [0, 1],
// so 0.5 is zero, 1 is +full scale, 0 is -full scale; as a Unorm (core/unorm.hpp, 0.5 = 16384).
// Merit figure (seed 000, Eq. (2)):
//   F = sqrt(fx² + fy² + fz² + S (mx² + my² + mz²))
// with S = 100 for N·m (the paper's S = 1 with N·dm; docs/conventions.md, "Merit figure").
// Cost: normalise() six multiplies by precomputed reciprocals and six conversions; merit() one sqrt.
#pragma once

#include <cmath>

#include "core/normalised_wrench.hpp"
#include "core/unorm.hpp"
#include "ft/ft_types.hpp"
#include "platform/status.hpp"

namespace ftskill::ft {

constexpr float kMeritScaleNm = 100.0f;  // S for moments in N·m (docs/conventions.md, "Merit figure")

inline float merit_figure(const Vec6& w, float s = kMeritScaleNm) {
  return std::sqrt(w.head<3>().squaredNorm() + s * w.tail<3>().squaredNorm());
}

struct NormalisationConfig {
  float full_scale[kAxes] = {40.0f, 40.0f, 40.0f, 2.0f, 2.0f, 2.0f};  // N, N·m; > 0
  float merit_scale = kMeritScaleNm;  // S of Eq. (2), >= 0
};

class Normaliser {
 public:
  // kInvalidArgument for a non-positive or non-finite full scale or a negative S.
  [[nodiscard]] Status configure(const NormalisationConfig& config) {
    for (float s : config.full_scale) {
      if (!std::isfinite(s) || !(s > 0.0f)) return Status::kInvalidArgument;
    }
    if (!std::isfinite(config.merit_scale) || config.merit_scale < 0.0f) return Status::kInvalidArgument;
    for (int i = 0; i < kAxes; ++i) half_over_scale_[i] = 0.5f / config.full_scale[i];
    merit_scale_ = config.merit_scale;
    return Status::kOk;
  }
  void normalise(const Vec6& w, NormalisedWrench& out) const {
    for (int i = 0; i < kAxes; ++i) out.v[i] = unorm_from_float(0.5f + w(i) * half_over_scale_[i]);
  }
  float merit(const Vec6& w) const { return merit_figure(w, merit_scale_); }

 private:
  float half_over_scale_[kAxes] = {0.0125f, 0.0125f, 0.0125f, 0.25f, 0.25f, 0.25f};
  float merit_scale_ = kMeritScaleNm;
};

}  // namespace ftskill::ft
