// firmware/som/som_timing.cpp — see som_timing.hpp.
#include "som/som_timing.hpp"

namespace ftskill::som {

void TimingWatch::set_windows(const RegionWindow* windows, int count) {
  count_ = count < 0 ? 0 : (count > kMaxLabelNames ? kMaxLabelNames : count);
  any_window_ = false;
  required_ = 0;
  for (int l = 0; l < kMaxLabelNames; ++l) {
    window_[l] = l < count_ ? windows[l] : RegionWindow{};
    if (window_[l].holds()) any_window_ = true;
    if (window_[l].holds() && window_[l].required()) required_ |= 1u << l;
  }
  begin_contact();
  counters_.contacts = 0;
}

void TimingWatch::begin_contact() {
  visited_ = 0;
  outside_reported_ = 0;
  skipped_reported_ = 0;
  alarmed_ = false;
  ++counters_.contacts;
}

std::uint8_t TimingWatch::on_sample(std::uint32_t t_ms, Label label) {
  if (!any_window_) return 0;
  std::uint8_t begun = 0;
  if (label != kUnlabelled && label < count_) {
    const std::uint32_t bit = 1u << label;
    visited_ |= bit;
    const RegionWindow& w = window_[label];
    if (w.holds() && (t_ms < w.earliest_ms || t_ms > w.latest_ms) && (outside_reported_ & bit) == 0) {
      outside_reported_ |= bit;
      ++counters_.outside;
      begun |= kTimingOutside;
    }
  }
  std::uint32_t pending = required_ & ~visited_ & ~skipped_reported_;
  for (int l = 0; pending != 0; ++l, pending >>= 1) {
    if ((pending & 1u) != 0 && t_ms > window_[l].latest_ms) {
      skipped_reported_ |= 1u << l;
      ++counters_.skipped;
      begun |= kTimingSkipped;
    }
  }
  if (begun != 0) alarmed_ = true;
  return begun;
}

std::uint8_t TimingWatch::end_contact() {
  const std::uint32_t missed = required_ & ~visited_ & ~skipped_reported_;
  if (missed == 0) return 0;
  for (std::uint32_t m = missed; m != 0; m &= m - 1) ++counters_.skipped;
  skipped_reported_ |= missed;
  alarmed_ = true;
  return kTimingSkipped;
}

}  // namespace ftskill::som
