#include "ft/health.hpp"

#include <cmath>

namespace ftskill::ft {

std::uint16_t check_counts(const RawGaugeSample& s, const OverloadConfig& overload, const HealthConfig& health) {
  std::uint16_t bits = 0;
  for (int i = 0; i < s.channels && i < RawGaugeSample::kMaxChannels; ++i) {
    const std::int32_t c = s.counts[i];
    if (c < health.count_min || c > health.count_max) bits |= fault_bit(FtFault::kOutOfRange);
    if (c <= overload.rail_low || c >= overload.rail_high) bits |= fault_bit(FtFault::kGaugeSaturated);
  }
  return bits;
}

bool StuckDetector::update(const float* v, int n) {
  if (window_ == 0) return false;
  if (seen_ == 0) {
    for (int i = 0; i < n; ++i) min_[i] = max_[i] = v[i];
  } else {
    for (int i = 0; i < n; ++i) {
      if (v[i] < min_[i]) min_[i] = v[i];
      if (v[i] > max_[i]) max_[i] = v[i];
    }
  }
  if (++seen_ < window_) return stuck_;
  bool any_stuck = false;
  for (int i = 0; i < n; ++i) {
    if (max_[i] - min_[i] <= noise_) any_stuck = true;
  }
  stuck_ = any_stuck;
  seen_ = 0;
  return stuck_;
}

}  // namespace ftskill::ft
