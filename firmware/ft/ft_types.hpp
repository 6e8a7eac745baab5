// firmware/ft/ft_types.hpp — value types shared by the stages of the F/T pipeline: the six-vector,
// the fault codes and their names. Order of every six-vector: fx, fy, fz (N), mx, my, mz (N·m).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "platform/wrench.hpp"

namespace ftskill::ft {

using Vec3 = Eigen::Matrix<float, 3, 1>;
using Vec6 = Eigen::Matrix<float, 6, 1>;
using Mat3 = Eigen::Matrix<float, 3, 3>;

constexpr int kAxes = 6;

inline Vec6 to_vec6(const Wrench& w) {
  Vec6 v;
  v << w.fx, w.fy, w.fz, w.mx, w.my, w.mz;
  return v;
}

inline Wrench to_wrench(const Vec6& v, std::uint64_t timestamp_us) {
  Wrench w;
  w.fx = v(0);
  w.fy = v(1);
  w.fz = v(2);
  w.mx = v(3);
  w.my = v(4);
  w.mz = v(5);
  w.timestamp_us = timestamp_us;
  return w;
}

// Why a sample is not to be trusted. Each code has its own counter (FtCounters::faults). The
// values are stable: CAN fault frames and `ftskill ft` output carry them.
enum class FtFault : std::uint8_t {
  kNone = 0,
  kNotCalibrated = 1,     // no valid configuration loaded yet
  kChannelMismatch = 2,   // the sample has another channel count than the calibration
  kDeviceStatus = 3,      // the front end's status word has a fault bit set (HealthConfig mask)
  kOutOfRange = 4,        // a count or wrench component outside what the source can produce
  kNonFinite = 5,         // NaN or infinity from a host source or the arithmetic
  kGaugeSaturated = 6,    // a gauge count at or past its rail: the wrench is unknown
  kStuckSignal = 7,       // a channel did not change beyond noise over the stuck window
  kForceLimit = 8,        // |f| on an axis over its limit (default 40 N, seed 000)
  kTorqueLimit = 9,       // |m| on an axis over its limit (default 2 N·m = 20 N·dm, seed 000)
  kFrontEndCrc = 10,      // the front end dropped a frame that failed its CRC
  kDataReadyTimeout = 11, // no sample within the data-ready timeout
  kFrontEndError = 12,    // the front end reported an I/O error
};
constexpr int kFaultCodeCount = 13;

constexpr std::uint16_t fault_bit(FtFault f) { return static_cast<std::uint16_t>(1u << static_cast<unsigned>(f)); }

// Stable short name ("force_limit"), for consoles and CSV. Never null.
constexpr const char* to_string(FtFault f) {
  switch (f) {
    case FtFault::kNone: return "none";
    case FtFault::kNotCalibrated: return "not_calibrated";
    case FtFault::kChannelMismatch: return "channel_mismatch";
    case FtFault::kDeviceStatus: return "device_status";
    case FtFault::kOutOfRange: return "out_of_range";
    case FtFault::kNonFinite: return "non_finite";
    case FtFault::kGaugeSaturated: return "gauge_saturated";
    case FtFault::kStuckSignal: return "stuck_signal";
    case FtFault::kForceLimit: return "force_limit";
    case FtFault::kTorqueLimit: return "torque_limit";
    case FtFault::kFrontEndCrc: return "front_end_crc";
    case FtFault::kDataReadyTimeout: return "data_ready_timeout";
    case FtFault::kFrontEndError: return "front_end_error";
  }
  return "unknown";
}

}  // namespace ftskill::ft
