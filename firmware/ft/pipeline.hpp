// firmware/ft/pipeline.hpp — the F/T acquisition path from raw gauge counts to what the
// classifiers read: one composed, fixed-size object.
//
//   raw counts --calibration--> sensor wrench --tool load--> --tare--> --tool frame-->
//     --overload limits--> --low-pass--> filtered tool wrench --> normalised [0,1]^6, merit F
//
// Every sample is checked (health.hpp) before and after calibration. A sample with any fault
// comes out with valid = false, its normalised vector held at 0.5 (zero) and its fault counted;
// it does not update the tare, the drift watch or the filter, so a faulted sample never reaches
// the classifiers nor leaves a trace in the state. Overload is judged on the unfiltered tool
// wrench, so it is flagged in the same sample. When TareConfig::at_startup is set, samples before
// the first tare are not valid either (tared = false); without it an untared sample is valid. The
// filter state starts at the first unfaulted sample (no start-up transient) and again after every
// tare.
//
// Integration: configure() once from the configuration store; feed process() from the front end
// (FtAcquisition does) or process_wrench() from a host source that already gives N and N·m.
// set_robot_state() and set_gravity_direction() come from the robot side (CAN), request_tare()
// from a command. Thread model: one thread (the acquisition task). No allocation, no exceptions.
// Cost: process() is O(channels x 6) + O(6 biquads); see docs/performance.md for instruction
// counts. Memory: sizeof(FtPipeline) is about 1.6 KiB (a copy of the configuration, the stages'
// state); FtAcquisition adds about 150 B.
#pragma once

#include <cstdint>

#include "core/normalised_wrench.hpp"
#include "core/unorm.hpp"
#include "ft/calibration.hpp"
#include "ft/filter.hpp"
#include "ft/frames.hpp"
#include "ft/ft_types.hpp"
#include "ft/health.hpp"
#include "ft/normalise.hpp"
#include "ft/tare.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/status.hpp"
#include "platform/wrench.hpp"

namespace ftskill::ft {

struct FtConfig {
  CalibrationConfig calibration{};
  ToolLoadConfig tool_load{};
  TareConfig tare{};
  ToolFrameConfig tool_frame{};
  OverloadConfig overload{};
  FilterConfig filter{};
  NormalisationConfig normalisation{};
  HealthConfig health{};
};

// Which part of an FtConfig configure() refused.
enum class FtConfigError : std::uint8_t {
  kNone = 0,
  kCalibration,    // see Calibration::last_check()
  kToolLoad,
  kTare,
  kToolFrame,
  kOverload,       // rails not low < high, or a limit not > 0
  kFilter,         // a cutoff outside [1 Hz, fs/3] (0 = off) or a bad sample rate
  kNormalisation,
  kHealth,         // count_min >= count_max, a non-positive max_abs or a negative noise
};

constexpr const char* to_string(FtConfigError e) {
  switch (e) {
    case FtConfigError::kNone: return "none";
    case FtConfigError::kCalibration: return "calibration";
    case FtConfigError::kToolLoad: return "tool_load";
    case FtConfigError::kTare: return "tare";
    case FtConfigError::kToolFrame: return "tool_frame";
    case FtConfigError::kOverload: return "overload";
    case FtConfigError::kFilter: return "filter";
    case FtConfigError::kNormalisation: return "normalisation";
    case FtConfigError::kHealth: return "health";
  }
  return "unknown";
}

struct FtOutput {
  Wrench wrench{};                 // tool frame, compensated, tared, filtered, SI; when faulted the
                                   // unfiltered tool wrench, or zero if the fault came before one existed
  NormalisedWrench normalised{};    // fx fy fz mx my mz, 0.5 = zero; all 0.5 when not valid
  float merit = 0.0f;              // seed 000 Eq. (2) of `wrench`
  FtFault fault = FtFault::kNone;  // the first fault found (pipeline order), kNone if none
  std::uint16_t fault_mask = 0;    // every fault found, as fault_bit()s
  bool tared = false;              // a bias exists
  bool valid = false;              // no fault, and tared (or no tare at start-up configured): the
                                   // classifiers may use it
};

struct FtCounters {
  std::uint32_t samples = 0;       // process() + process_wrench() + report_fault() calls
  std::uint32_t valid = 0;
  std::uint32_t faults[kFaultCodeCount] = {};  // samples with each fault (a sample may count in several)
  std::uint32_t faulted_samples = 0;
  std::uint32_t tares = 0;
  std::uint32_t tare_refusals = 0;  // refused requests and abandoned tares
  std::uint32_t drift_warnings = 0;
  std::uint32_t retares = 0;
};

class FtPipeline {
 public:
  FtPipeline() = default;
  FtPipeline(const FtPipeline&) = delete;
  FtPipeline& operator=(const FtPipeline&) = delete;

  // Validate every stage, then load them all (all or nothing). kInvalidArgument with
  // config_error() naming the stage otherwise; the previous configuration stays. Resets the
  // tare (and starts one at the next sample when tare.at_startup), the filter and the health.
  [[nodiscard]] Status configure(const FtConfig& config);
  bool configured() const { return configured_; }
  FtConfigError config_error() const { return config_error_; }
  CalibrationCheck calibration_check() const { return calibration_check_; }  // of the last configure()
  const FtConfig& config() const { return config_; }

  // One raw sample through the whole pipeline. O(1) bounded; see the file comment.
  FtOutput process(const RawGaugeSample& sample);
  // A wrench (sensor frame, N and N·m) from a host source through everything after calibration.
  FtOutput process_wrench(const Wrench& sensor_wrench);
  // A sample the front end could not deliver (kFrontEndCrc, kDataReadyTimeout, kFrontEndError):
  // counted like any faulted sample; the output is invalid.
  FtOutput report_fault(FtFault fault, std::uint64_t timestamp_us);

  // The robot's state, used to refuse tares and pause the drift watch. O(1).
  void set_robot_state(bool moving, bool in_contact) {
    moving_ = moving;
    in_contact_ = in_contact;
  }
  // Gravity direction in the sensor frame (from the robot's tool orientation); see ToolLoad.
  [[nodiscard]] Status set_gravity_direction(float x, float y, float z) { return tool_load_.set_gravity_direction(x, y, z); }
  // Or from the sensor's orientation quaternion (sensor -> world, world z up); see ToolLoad.
  [[nodiscard]] Status set_sensor_orientation(float qw, float qx, float qy, float qz) {
    return tool_load_.set_sensor_orientation(qw, qx, qy, qz);
  }
  // Start a tare from the next sample. kRefused with tare().refusal() saying why (moving,
  // in_contact: the robot says so or the wrench shows it); a request during a tare restarts its
  // window; kNotSupported before configure().
  [[nodiscard]] Status request_tare();

  const Tare& tare() const { return tare_; }
  const ToolLoad& tool_load() const { return tool_load_; }
  const WrenchFilter& filter() const { return filter_; }
  const FtCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = FtCounters{}; }

 private:
  FtOutput finish(const Vec6& sensor_wrench, std::uint16_t faults, std::uint64_t timestamp_us);
  FtOutput faulted(const Vec6& tool_wrench, std::uint16_t faults, std::uint64_t timestamp_us);

  FtConfig config_{};
  bool configured_ = false;
  FtConfigError config_error_ = FtConfigError::kNone;
  CalibrationCheck calibration_check_ = CalibrationCheck::kOk;
  Calibration calibration_{};
  ToolLoad tool_load_{};
  Tare tare_{};
  ToolFrame tool_frame_{};
  WrenchFilter filter_{};
  Normaliser normaliser_{};
  StuckDetector stuck_{};
  bool filter_primed_ = false;  // the filter starts from the first valid sample
  Vec6 last_compensated_ = Vec6::Zero();  // of the last unfaulted sample: does it show contact?
  bool moving_ = false;
  bool in_contact_ = false;
  FtCounters counters_{};
};

}  // namespace ftskill::ft
