// firmware/skill/measurement_window.hpp — one settled measurement: the percepts after a motion's
// acknowledgement, first skipped while the contact settles, then averaged.
//
// begin() starts a window: the next settle_samples percepts are skipped, the average_samples after
// them are summed; the percept that completes the sum makes accumulate() return true and result()
// hold the averages (pattern and merit rounded to nearest, Mz truncated towards zero). A window
// stays complete until the next begin(); accumulate() after completion keeps summing (the
// controller never calls it then).
//
// The guard flag is separate from the window's samples: it records whether any percept noted since
// the last clear_guard() reached a merit threshold (the acquisition's force guard), including the
// percepts that arrive while the motion is still in flight. The controller clears it when it issues
// a motion.
//
// vetoed() says whether a monitor vetoed learning from any percept averaged into the window
// (Percept::learning_vetoed): the controller learns nothing from such a measurement.
//
// A window that saw an unsafe percept is not used: the controller's safety check stops before
// accumulate() and every path back to motion starts a new window with begin().
//
// Cost: begin() and accumulate() O(6), no allocation; the object is 72 bytes on the board.
#pragma once

#include <cstdint>

#include "core/contract.hpp"
#include "core/percept.hpp"

namespace ftskill::skill {

// The averages of one window.
struct Measurement {
  NormalisedWrench pattern;
  std::uint32_t merit_milli = 0;  // merit figure x 1000
  std::int32_t mz_mNm = 0;        // moment about Z, mN·m
};

class MeasurementWindow {
 public:
  static constexpr std::uint16_t kMaxAverageSamples = 64;  // keeps the sums within 32 bits

  // Starts a window. Contract: 1 <= average_samples <= kMaxAverageSamples.
  void begin(std::uint16_t settle_samples, std::uint16_t average_samples) {
    FTSKILL_EXPECT(average_samples >= 1 && average_samples <= kMaxAverageSamples);
    skip_left_ = settle_samples;
    average_ = average_samples;
    averaged_ = 0;
    for (std::uint32_t& s : sum_) s = 0;
    merit_sum_ = 0;
    mz_sum_ = 0;
    vetoed_ = false;
  }

  // Adds p to the window; true when p completed it (result() is then the new measurement).
  bool accumulate(const Percept& p) {
    if (skip_left_ > 0) {
      --skip_left_;
      return false;
    }
    if (p.learning_vetoed) vetoed_ = true;
    for (int i = 0; i < 6; ++i) sum_[i] += p.pattern.v[i];
    merit_sum_ += p.merit_milli;
    mz_sum_ += p.moment_mNm[2];
    ++averaged_;
    if (averaged_ < average_) return false;
    const std::uint32_t n = averaged_;
    for (int i = 0; i < 6; ++i) measured_.pattern.v[i] = static_cast<Unorm>((sum_[i] + n / 2) / n);
    measured_.merit_milli = static_cast<std::uint32_t>((merit_sum_ + n / 2) / n);
    measured_.mz_mNm = static_cast<std::int32_t>(mz_sum_ / static_cast<std::int64_t>(n));
    return true;
  }

  // The last completed measurement (all zero wrench before the first).
  const Measurement& result() const { return measured_; }

  // A monitor vetoed learning from a percept averaged since begin().
  bool vetoed() const { return vetoed_; }

  void clear_guard() { guard_hit_ = false; }
  // Sets the guard flag when p's merit is at or above guard_merit_milli.
  void note_guard(const Percept& p, std::uint32_t guard_merit_milli) {
    if (p.merit_milli >= guard_merit_milli) guard_hit_ = true;
  }
  bool guard_hit() const { return guard_hit_; }

 private:
  std::uint16_t skip_left_ = 0;
  std::uint16_t average_ = 1;
  std::uint16_t averaged_ = 0;
  bool guard_hit_ = false;
  bool vetoed_ = false;
  std::uint32_t sum_[6] = {};
  std::uint64_t merit_sum_ = 0;
  std::int64_t mz_sum_ = 0;
  Measurement measured_;
};

}  // namespace ftskill::skill
