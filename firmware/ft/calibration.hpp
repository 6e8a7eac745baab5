// firmware/ft/calibration.hpp — raw gauge counts to a wrench in the sensor frame, and back.
//
//   wrench = M (counts - offsets)          M: 6 x channels, N or N·m per count
//
// M and the per-channel offsets come from the transducer's calibration sheet (configuration);
// up to RawGaugeSample::kMaxChannels (8) channels, at least 6. configure() validates before it
// changes anything: channel count in [6, 8], every entry finite, rank(M) = 6 (else the six axes
// cannot all be measured). A refusal keeps the previous calibration and says why (last_check()).
//
// gauge_counts_for_wrench() is the inverse used by simulations and tests to feed the pipeline raw
// counts: the minimum-norm counts = offsets + M^T (M M^T)^-1 w, rounded to nearest (for a square
// M this is M^-1 w exactly).
//
// Cost: apply() is one 6 x 8 matrix-vector product (48 multiply-adds), no allocation, no branch
// on data. configure() and gauge_counts_for_wrench() eliminate a 6 x 6 Gram matrix with full
// pivoting (about 2,000 flops, gauge_counts_for_wrench() in double); configuration-time cost.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "ft/ft_types.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/status.hpp"

namespace ftskill::ft {

constexpr int kMaxChannels = RawGaugeSample::kMaxChannels;
constexpr int kMinChannels = 6;

struct CalibrationConfig {
  std::uint8_t channels = 6;            // gauge channels in use, 6..8
  float matrix[kAxes][kMaxChannels] = {};  // row: fx fy fz mx my mz; column: channel. Unused columns 0
  float offsets[kMaxChannels] = {};     // counts at zero load, per channel
};

enum class CalibrationCheck : std::uint8_t {
  kOk = 0,
  kBadChannelCount,  // channels outside [6, 8]
  kNonFinite,        // a NaN or infinity in the matrix or offsets
  kRankDeficient,    // rank(M) < 6: some wrench direction is invisible
  kUnusedColumnSet,  // a column past `channels` is non-zero
};

constexpr const char* to_string(CalibrationCheck c) {
  switch (c) {
    case CalibrationCheck::kOk: return "ok";
    case CalibrationCheck::kBadChannelCount: return "channel count must be 6..8";
    case CalibrationCheck::kNonFinite: return "matrix or offsets not finite";
    case CalibrationCheck::kRankDeficient: return "matrix rank below 6";
    case CalibrationCheck::kUnusedColumnSet: return "matrix column past the channel count is not zero";
  }
  return "unknown";
}

// Validate a calibration without loading it. O(factorisation of a 6 x 8 matrix).
CalibrationCheck check_calibration(const CalibrationConfig& config);

// A diagonal calibration for sources that already deliver per-axis counts (ATI Net F/T: counts
// per force unit and per torque unit from its configuration). channels = 6, offsets 0.
// counts_per_n and counts_per_nm must be finite and non-zero (else the check refuses it).
CalibrationConfig diagonal_calibration(float counts_per_n, float counts_per_nm);

class Calibration {
 public:
  // kOk and loaded, or kInvalidArgument with last_check() saying why (previous one kept).
  [[nodiscard]] Status configure(const CalibrationConfig& config);
  bool configured() const { return configured_; }
  CalibrationCheck last_check() const { return last_check_; }
  std::uint8_t channels() const { return channels_; }
  const CalibrationConfig& config() const { return config_; }

  // counts[0 .. channels) -> sensor-frame wrench. Unused channels are ignored. Before a successful
  // configure() it returns zeros. counts - offsets is exact in float for 24-bit converters.
  Vec6 apply(const std::int32_t* counts) const {
    Vec6 w = Vec6::Zero();
    for (int c = 0; c < channels_; ++c) {
      const float x = static_cast<float>(counts[c]) - offsets_[c];
      for (int r = 0; r < kAxes; ++r) w(r) += columns_[c][r] * x;
    }
    return w;
  }

 private:
  CalibrationConfig config_{};
  float columns_[kMaxChannels][kAxes] = {};  // M by columns: one channel's contribution is contiguous
  float offsets_[kMaxChannels] = {};
  std::uint8_t channels_ = 0;
  bool configured_ = false;
  CalibrationCheck last_check_ = CalibrationCheck::kOk;
};

// Inverse calibration: the raw counts a transducer with this calibration reports under wrench w
// (sensor frame, SI). Fills out.counts[0 .. channels), out.channels; leaves timestamp and
// sequence untouched. kInvalidArgument when the calibration fails check_calibration() or w is not
// finite; kOutOfRange when a count does not fit in 32 bits (out unchanged in both cases).
[[nodiscard]] Status gauge_counts_for_wrench(const CalibrationConfig& config, const Wrench& w,
                                             RawGaugeSample& out);

}  // namespace ftskill::ft
