// firmware/som/som_timing.hpp — seed 003 §5.2: "to every region on the map the moment at which it
// must activate". Each labelled region of a map may carry a timing window (RegionWindow,
// som_image.hpp): the earliest and latest time after first contact at which it may win, and
// whether every contact must visit it. TimingWatch follows one contact at a time and raises
//   - an "outside" alarm when the winner's region is active outside its window (once per region
//     and contact: the first sample that does it);
//   - a "skipped" alarm when a required region's latest time has passed in this contact without
//     the region having won, or the contact ended without it (once per region and contact).
// Regions without a window (and unknown or unlabelled winners) raise nothing. The board's monitor
// (som_monitor.hpp) and `ftskill som eval` run the same code.
// COST: on_sample() is O(L) for L labels with a required region (a mask test each), O(1) else;
// no heap. Memory: the windows (5 B a label, 32 labels) and three masks.
#pragma once

#include <cstdint>

#include "som/som.hpp"
#include "som/som_image.hpp"

namespace ftskill::som {

constexpr std::uint8_t kTimingOutside = 0x01;
constexpr std::uint8_t kTimingSkipped = 0x02;

struct TimingCounters {
  std::uint32_t contacts = 0;  // contacts followed
  std::uint32_t outside = 0;   // outside alarms
  std::uint32_t skipped = 0;   // skipped alarms
};

class TimingWatch {
 public:
  // The windows of labels 0 .. count-1 (count clamped to kMaxLabelNames). Ends the contact.
  void set_windows(const RegionWindow* windows, int count);
  // True when some region has a window (else on_sample() never alarms).
  bool has_windows() const { return any_window_; }
  // A new contact begins: nothing visited, no alarm.
  void begin_contact();
  // One sample of the contact, t_ms after its first sample, won by `label` (kUnlabelled for an
  // unknown or unlabelled winner). Returns the alarms (kTimingOutside, kTimingSkipped) that begin
  // with this sample; 0 when none.
  std::uint8_t on_sample(std::uint32_t t_ms, Label label);
  // The contact ended: kTimingSkipped when a required region was not visited (and not yet
  // reported), else 0. The next sample needs begin_contact() first.
  std::uint8_t end_contact();
  // Some alarm was raised in this contact.
  bool alarmed() const { return alarmed_; }
  const TimingCounters& counters() const { return counters_; }

 private:
  RegionWindow window_[kMaxLabelNames] = {};
  int count_ = 0;
  bool any_window_ = false;
  std::uint32_t required_ = 0;          // mask of the required regions
  std::uint32_t visited_ = 0;           // regions that won in this contact
  std::uint32_t outside_reported_ = 0;  // regions whose outside alarm was raised in this contact
  std::uint32_t skipped_reported_ = 0;
  bool alarmed_ = false;
  TimingCounters counters_{};
};

}  // namespace ftskill::som
