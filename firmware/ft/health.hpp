// firmware/ft/health.hpp — is the sample trustworthy: overload and sensor-health checks.
//
// Overload (seed 000: 40 N and 20 N·dm "to secure the operations"):
//   - a gauge count at or beyond its rail (rail_low / rail_high): the converter saturated, the
//     wrench is unknown -> kGaugeSaturated;
//   - |component| over its per-axis limit (tool frame, after compensation and tare, before the
//     low-pass so the fault comes in the same sample) -> kForceLimit / kTorqueLimit.
// Health:
//   - counts outside [count_min, count_max] (more bits than the converter has) or a wrench
//     component over max_abs_* from a host source -> kOutOfRange; NaN/inf -> kNonFinite;
//   - a channel whose max - min over `stuck_window` samples is <= stuck_noise -> kStuckSignal,
//     raised at the end of such a window and held until a window shows change;
//   - device status bits in device_status_fault_mask -> kDeviceStatus.
// Cost: check_counts() O(channels); StuckDetector::update() O(channels). No allocation.
#pragma once

#include <cmath>
#include <cstdint>

#include "ft/ft_types.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/status.hpp"

namespace ftskill::ft {

struct OverloadConfig {
  std::int32_t rail_low = -8388000;   // counts <= this: saturated (24-bit ADC: -8388608 is the rail)
  std::int32_t rail_high = 8388000;   // counts >= this: saturated (24-bit ADC: 8388607)
  float limit[kAxes] = {40.0f, 40.0f, 40.0f, 2.0f, 2.0f, 2.0f};  // N, N·m; > 0
};

struct HealthConfig {
  std::int32_t count_min = -8388608;  // a 24-bit converter cannot report less
  std::int32_t count_max = 8388607;
  float max_abs_force_n = 10000.0f;   // host wrench sources: beyond this a value is garbage
  float max_abs_torque_nm = 1000.0f;
  std::uint32_t stuck_window = 500;   // samples; 0 disables the stuck check
  float stuck_noise = 0.0f;           // counts (gauge input) or N / N·m (wrench input)
  std::uint16_t device_status_fault_mask = 0;  // ADS131M06: e.g. CRC_ERR (bit 12) | RESET (bit 10)
};

// Fault bits (fault_bit()) of one raw sample's counts: range and rails.
std::uint16_t check_counts(const RawGaugeSample& s, const OverloadConfig& overload, const HealthConfig& health);

// kForceLimit / kTorqueLimit bits for a tool-frame wrench.
inline std::uint16_t check_limits(const Vec6& w, const OverloadConfig& overload) {
  std::uint16_t bits = 0;
  for (int i = 0; i < kAxes; ++i) {
    if (std::fabs(w(i)) > overload.limit[i]) bits |= fault_bit(i < 3 ? FtFault::kForceLimit : FtFault::kTorqueLimit);
  }
  return bits;
}

class StuckDetector {
 public:
  void configure(std::uint32_t window, float noise) {
    window_ = window;
    noise_ = noise;
    reset();
  }
  void reset() {
    seen_ = 0;
    stuck_ = false;
  }
  // Feed `n` values (n <= 8); returns whether the signal is currently judged stuck.
  bool update(const float* v, int n);
  bool stuck() const { return stuck_; }

 private:
  std::uint32_t window_ = 0;
  float noise_ = 0.0f;
  std::uint32_t seen_ = 0;
  bool stuck_ = false;
  float min_[RawGaugeSample::kMaxChannels] = {};
  float max_[RawGaugeSample::kMaxChannels] = {};
};

}  // namespace ftskill::ft
