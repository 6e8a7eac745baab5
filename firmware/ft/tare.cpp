#include "ft/tare.hpp"

#include <cmath>

namespace ftskill::ft {

namespace {
constexpr std::uint32_t kMaxWindow = 1000000;
bool positive_finite(float v) { return std::isfinite(v) && v > 0.0f; }
}  // namespace

Status Tare::configure(const TareConfig& config) {
  if (config.window_samples == 0 || config.window_samples > kMaxWindow) return Status::kInvalidArgument;
  if (config.drift_window_samples == 0 || config.drift_window_samples > kMaxWindow) return Status::kInvalidArgument;
  if (!positive_finite(config.stillness_force_n) || !positive_finite(config.stillness_torque_nm) ||
      !positive_finite(config.contact_force_n) || !positive_finite(config.contact_torque_nm) ||
      !positive_finite(config.drift_force_n) || !positive_finite(config.drift_torque_nm)) {
    return Status::kInvalidArgument;
  }
  if (static_cast<std::uint8_t>(config.drift_action) > 2) return Status::kInvalidArgument;
  config_ = config;
  state_ = TareState::kUntared;
  refusal_ = TareRefusal::kNone;
  has_bias_ = false;
  bias_.setZero();
  drift_warning_ = false;
  startup_pending_ = config.at_startup;
  restart_drift_window();
  return Status::kOk;
}

bool Tare::over(const Vec6& v, float force, float torque) const {
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(v(i)) > force || std::fabs(v(i + 3)) > torque) return true;
  }
  return false;
}

bool Tare::shows_contact(const Vec6& w) const {
  return has_bias_ && over(w - bias_, config_.contact_force_n, config_.contact_torque_nm);
}

Status Tare::request(bool moving, bool in_contact) {
  if (moving) {
    refusal_ = TareRefusal::kMoving;
    return Status::kRefused;
  }
  if (in_contact) {
    refusal_ = TareRefusal::kInContact;
    return Status::kRefused;
  }
  refusal_ = TareRefusal::kNone;
  start_collecting();
  return Status::kOk;
}

void Tare::start_collecting() {
  state_ = TareState::kCollecting;
  collected_ = 0;
  sum_.setZero();
}

void Tare::restart_drift_window() {
  drift_sum_.setZero();
  drift_collected_ = 0;
}

TareEvent Tare::update(const Vec6& w, bool moving, bool in_contact) {
  if (startup_pending_) {
    startup_pending_ = false;
    start_collecting();
  }
  const bool contact = in_contact || shows_contact(w);
  if (state_ == TareState::kCollecting) {
    if (moving || contact) {
      refusal_ = moving ? TareRefusal::kMoving : TareRefusal::kInContact;
      state_ = has_bias_ ? TareState::kTared : TareState::kUntared;
      return TareEvent::kAbandoned;
    }
    if (collected_ == 0) {
      min_ = w;
      max_ = w;
    } else {
      min_ = min_.cwiseMin(w);
      max_ = max_.cwiseMax(w);
    }
    sum_ += w;
    ++collected_;
    if (collected_ < config_.window_samples) return TareEvent::kNone;
    if (over(max_ - min_, config_.stillness_force_n, config_.stillness_torque_nm)) {
      refusal_ = TareRefusal::kNotStill;
      state_ = has_bias_ ? TareState::kTared : TareState::kUntared;
      return TareEvent::kAbandoned;
    }
    bias_ = sum_ / static_cast<float>(collected_);
    has_bias_ = true;
    state_ = TareState::kTared;
    drift_warning_ = false;
    restart_drift_window();
    return TareEvent::kTared;
  }
  if (state_ != TareState::kTared || config_.drift_action == DriftAction::kOff) return TareEvent::kNone;
  if (moving || contact) {
    restart_drift_window();
    return TareEvent::kNone;
  }
  drift_sum_ += w - bias_;
  if (++drift_collected_ < config_.drift_window_samples) return TareEvent::kNone;
  last_drift_ = drift_sum_ / static_cast<float>(drift_collected_);
  restart_drift_window();
  if (!over(last_drift_, config_.drift_force_n, config_.drift_torque_nm)) return TareEvent::kNone;
  if (config_.drift_action == DriftAction::kRetare) {
    bias_ += last_drift_;
    return TareEvent::kRetared;
  }
  drift_warning_ = true;
  return TareEvent::kDriftWarning;
}

}  // namespace ftskill::ft
