// firmware/ft/tare.hpp — the zero (bias) of the compensated sensor-frame wrench, and the watch on
// its drift.
//
// Tare: request() starts averaging the next `window_samples` samples; the mean becomes the bias
// that apply() subtracts. It is refused (kRefused, refusal() says why) while the robot reports
// motion or contact, or while the wrench itself shows contact (|w - bias| over the contact
// thresholds on any axis, once a bias exists). A tare in progress is abandoned when motion or
// contact starts, or when the window's spread (max - min on an axis) exceeds the stillness
// thresholds; the previous bias stays. With `at_startup` a tare begins on the first sample.
//
// Drift: while tared, not moving and not in contact, the mean of (w - bias) over
// `drift_window_samples` is the drift. Past a drift threshold the watch counts a warning
// (DriftAction::kWarn, drift_warning() stays true until the next tare) or moves the bias by it
// (kRetare). Contact or motion restarts the drift window.
//
// Cost: update() is O(6) (sums, min, max); no sample buffer, no allocation.
#pragma once

#include <cstdint>

#include "ft/ft_types.hpp"
#include "platform/status.hpp"

namespace ftskill::ft {

enum class DriftAction : std::uint8_t { kOff = 0, kWarn = 1, kRetare = 2 };

struct TareConfig {
  std::uint32_t window_samples = 256;  // 1 .. 1,000,000
  bool at_startup = true;              // begin a tare on the first sample; outputs are not valid before
  float stillness_force_n = 1.0f;      // max spread of a force axis within the window
  float stillness_torque_nm = 0.05f;   // max spread of a torque axis within the window
  float contact_force_n = 2.0f;        // |f - bias| over this on an axis: in contact
  float contact_torque_nm = 0.1f;
  DriftAction drift_action = DriftAction::kWarn;
  std::uint32_t drift_window_samples = 1000;  // 1 .. 1,000,000
  float drift_force_n = 0.5f;
  float drift_torque_nm = 0.025f;
};

enum class TareState : std::uint8_t { kUntared = 0, kCollecting, kTared };
enum class TareRefusal : std::uint8_t { kNone = 0, kMoving, kInContact, kNotStill, kNotConfigured };

constexpr const char* to_string(TareRefusal r) {
  switch (r) {
    case TareRefusal::kNone: return "none";
    case TareRefusal::kMoving: return "moving";
    case TareRefusal::kInContact: return "in_contact";
    case TareRefusal::kNotStill: return "not_still";
    case TareRefusal::kNotConfigured: return "not_configured";
  }
  return "unknown";
}

// What update() did with the sample, for the pipeline (a new bias resets the filter).
enum class TareEvent : std::uint8_t { kNone = 0, kTared, kAbandoned, kDriftWarning, kRetared };

class Tare {
 public:
  [[nodiscard]] Status configure(const TareConfig& config);  // kInvalidArgument: window or threshold out of range
  // Ask for a tare given the robot's state. kOk: collecting from the next sample. kRefused:
  // refusal() says why; a tare in progress goes on, the bias is unchanged.
  [[nodiscard]] Status request(bool moving, bool in_contact);
  // Feed one compensated, unfaulted sensor-frame sample. O(6).
  TareEvent update(const Vec6& w, bool moving, bool in_contact);
  Vec6 apply(const Vec6& w) const { return w - bias_; }
  // True when |w - bias| exceeds the contact threshold on some axis (false before the first tare).
  bool shows_contact(const Vec6& w) const;

  TareState state() const { return state_; }
  bool has_bias() const { return has_bias_; }
  TareRefusal refusal() const { return refusal_; }
  bool drift_warning() const { return drift_warning_; }
  const Vec6& bias() const { return bias_; }
  const Vec6& last_drift() const { return last_drift_; }
  const TareConfig& config() const { return config_; }

 private:
  void start_collecting();
  void restart_drift_window();
  bool over(const Vec6& v, float force, float torque) const;

  TareConfig config_{};
  TareState state_ = TareState::kUntared;
  TareRefusal refusal_ = TareRefusal::kNone;
  bool has_bias_ = false;
  bool startup_pending_ = true;
  bool drift_warning_ = false;
  Vec6 bias_ = Vec6::Zero();
  Vec6 sum_ = Vec6::Zero();
  Vec6 min_ = Vec6::Zero();
  Vec6 max_ = Vec6::Zero();
  std::uint32_t collected_ = 0;
  Vec6 drift_sum_ = Vec6::Zero();
  std::uint32_t drift_collected_ = 0;
  Vec6 last_drift_ = Vec6::Zero();
};

}  // namespace ftskill::ft
