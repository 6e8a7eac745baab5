#include "ft/pipeline.hpp"

#include <cmath>

namespace ftskill::ft {

namespace {

bool all_finite(const Vec6& v) {
  for (int i = 0; i < kAxes; ++i) {
    if (!std::isfinite(v(i))) return false;
  }
  return true;
}

FtFault first_fault(std::uint16_t mask) {
  // Pipeline order: why the sample cannot be read at all first, then what it says.
  constexpr FtFault kOrder[] = {FtFault::kNotCalibrated, FtFault::kFrontEndError,  FtFault::kDataReadyTimeout,
                                FtFault::kFrontEndCrc,   FtFault::kChannelMismatch, FtFault::kDeviceStatus,
                                FtFault::kOutOfRange,    FtFault::kNonFinite,      FtFault::kGaugeSaturated,
                                FtFault::kStuckSignal,   FtFault::kForceLimit,     FtFault::kTorqueLimit};
  for (FtFault f : kOrder) {
    if ((mask & fault_bit(f)) != 0) return f;
  }
  return FtFault::kNone;
}

bool positive_finite(float v) { return std::isfinite(v) && v > 0.0f; }

}  // namespace

Status FtPipeline::configure(const FtConfig& config) {
  // Validate everything into scratch stages first: all or nothing.
  Calibration calibration;
  ToolLoad tool_load;
  Tare tare;
  ToolFrame tool_frame;
  WrenchFilter filter;
  Normaliser normaliser;
  config_error_ = FtConfigError::kNone;
  const Status cal_status = calibration.configure(config.calibration);
  calibration_check_ = calibration.last_check();
  if (!ok(cal_status)) {
    config_error_ = FtConfigError::kCalibration;
    return Status::kInvalidArgument;
  }
  if (!ok(tool_load.configure(config.tool_load))) config_error_ = FtConfigError::kToolLoad;
  else if (!ok(tare.configure(config.tare))) config_error_ = FtConfigError::kTare;
  else if (!ok(tool_frame.configure(config.tool_frame))) config_error_ = FtConfigError::kToolFrame;
  else if (!ok(filter.configure(config.filter))) config_error_ = FtConfigError::kFilter;
  else if (!ok(normaliser.configure(config.normalisation))) config_error_ = FtConfigError::kNormalisation;
  if (config_error_ != FtConfigError::kNone) return Status::kInvalidArgument;
  if (!(config.overload.rail_low < config.overload.rail_high)) config_error_ = FtConfigError::kOverload;
  for (float l : config.overload.limit) {
    if (!positive_finite(l)) config_error_ = FtConfigError::kOverload;
  }
  if (config_error_ != FtConfigError::kNone) return Status::kInvalidArgument;
  const HealthConfig& h = config.health;
  if (!(h.count_min < h.count_max) || !positive_finite(h.max_abs_force_n) || !positive_finite(h.max_abs_torque_nm) ||
      !std::isfinite(h.stuck_noise) || h.stuck_noise < 0.0f) {
    config_error_ = FtConfigError::kHealth;
    return Status::kInvalidArgument;
  }
  config_ = config;
  calibration_ = calibration;
  tool_load_ = tool_load;
  tare_ = tare;
  tool_frame_ = tool_frame;
  filter_ = filter;
  normaliser_ = normaliser;
  stuck_.configure(h.stuck_window, h.stuck_noise);
  filter_primed_ = false;
  last_compensated_.setZero();
  configured_ = true;
  return Status::kOk;
}

Status FtPipeline::request_tare() {
  if (!configured_) return Status::kNotSupported;
  const Status s = tare_.request(moving_, in_contact_ || tare_.shows_contact(last_compensated_));
  if (!ok(s)) ++counters_.tare_refusals;
  return s;
}

FtOutput FtPipeline::process(const RawGaugeSample& sample) {
  if (!configured_) return report_fault(FtFault::kNotCalibrated, sample.timestamp_us);
  std::uint16_t faults = 0;
  if (sample.channels != calibration_.channels()) {
    return faulted(Vec6::Zero(), fault_bit(FtFault::kChannelMismatch), sample.timestamp_us);
  }
  if ((sample.device_status & config_.health.device_status_fault_mask) != 0) faults |= fault_bit(FtFault::kDeviceStatus);
  faults |= check_counts(sample, config_.overload, config_.health);
  float values[kMaxChannels];
  for (int i = 0; i < sample.channels; ++i) values[i] = static_cast<float>(sample.counts[i]);
  if (stuck_.update(values, sample.channels)) faults |= fault_bit(FtFault::kStuckSignal);
  return finish(calibration_.apply(sample.counts), faults, sample.timestamp_us);
}

FtOutput FtPipeline::process_wrench(const Wrench& sensor_wrench) {
  if (!configured_) return report_fault(FtFault::kNotCalibrated, sensor_wrench.timestamp_us);
  const Vec6 w = to_vec6(sensor_wrench);
  std::uint16_t faults = 0;
  if (!all_finite(w)) return faulted(Vec6::Zero(), fault_bit(FtFault::kNonFinite), sensor_wrench.timestamp_us);
  for (int i = 0; i < kAxes; ++i) {
    const float limit = i < 3 ? config_.health.max_abs_force_n : config_.health.max_abs_torque_nm;
    if (std::fabs(w(i)) > limit) faults |= fault_bit(FtFault::kOutOfRange);
  }
  float values[kAxes];
  for (int i = 0; i < kAxes; ++i) values[i] = w(i);
  if (stuck_.update(values, kAxes)) faults |= fault_bit(FtFault::kStuckSignal);
  return finish(w, faults, sensor_wrench.timestamp_us);
}

FtOutput FtPipeline::report_fault(FtFault fault, std::uint64_t timestamp_us) {
  return faulted(Vec6::Zero(), fault_bit(fault), timestamp_us);
}

FtOutput FtPipeline::finish(const Vec6& sensor_wrench, std::uint16_t faults, std::uint64_t timestamp_us) {
  if (!all_finite(sensor_wrench)) return faulted(Vec6::Zero(), faults | fault_bit(FtFault::kNonFinite), timestamp_us);
  const Vec6 compensated = tool_load_.compensate(sensor_wrench);
  const Vec6 tool = tool_frame_.apply(tare_.apply(compensated));
  faults |= check_limits(tool, config_.overload);
  if (faults != 0) return faulted(tool, faults, timestamp_us);

  last_compensated_ = compensated;
  const TareEvent event = tare_.update(compensated, moving_, in_contact_);
  Vec6 tool_now = tool;
  switch (event) {
    case TareEvent::kTared:
      ++counters_.tares;
      tool_now = tool_frame_.apply(tare_.apply(compensated));
      filter_.reset(tool_now);
      break;
    case TareEvent::kRetared:
      ++counters_.retares;
      tool_now = tool_frame_.apply(tare_.apply(compensated));
      filter_.reset(tool_now);
      break;
    case TareEvent::kAbandoned: ++counters_.tare_refusals; break;
    case TareEvent::kDriftWarning: ++counters_.drift_warnings; break;
    case TareEvent::kNone: break;
  }
  if (!filter_primed_) {
    filter_.reset(tool_now);  // no start-up transient from a zero state
    filter_primed_ = true;
  }
  const Vec6 filtered = filter_.apply(tool_now);
  FtOutput out;
  out.wrench = to_wrench(filtered, timestamp_us);
  out.merit = normaliser_.merit(filtered);
  out.tared = tare_.has_bias();
  out.valid = out.tared || !config_.tare.at_startup;
  ++counters_.samples;
  if (out.valid) {
    normaliser_.normalise(filtered, out.normalised);
    ++counters_.valid;
  }
  return out;
}

FtOutput FtPipeline::faulted(const Vec6& tool_wrench, std::uint16_t faults, std::uint64_t timestamp_us) {
  FtOutput out;
  out.wrench = to_wrench(tool_wrench, timestamp_us);
  out.merit = all_finite(tool_wrench) ? normaliser_.merit(tool_wrench) : 0.0f;
  out.fault = first_fault(faults);
  out.fault_mask = faults;
  out.tared = tare_.has_bias();
  out.valid = false;
  ++counters_.samples;
  ++counters_.faulted_samples;
  for (int f = 1; f < kFaultCodeCount; ++f) {
    if ((faults & (1u << f)) != 0) ++counters_.faults[f];
  }
  return out;
}

}  // namespace ftskill::ft
