// firmware/app/save_throttle.hpp — when the persist task may save the strategy's knowledge: only
// while nothing moves (a flash erase stalls the CPU), and at most once per min_interval_us, so the
// flash sectors last (docs/flash-store.md, "Wear"): the first save after boot may come at once,
// every later one waits until min_interval_us have passed since the last save.
//
// What a power cut can lose is what was learned since the last save: at most min_interval_us of
// learning (at one insertion a minute and the default 15 min, the pairs of the last 15
// insertions). min_interval_us 0 saves at the first idle period after every change (the tests'
// and the simulation's choice where they count saves).
// Cost: O(1); 16 bytes.
#pragma once

#include <cstdint>

namespace ftskill {

class SaveThrottle {
 public:
  explicit SaveThrottle(std::uint64_t min_interval_us) : min_interval_us_(min_interval_us) {}

  // True when a save may start now: something is unsaved, nothing moves, and the interval since
  // the last save has passed.
  bool due(std::uint64_t now_us, bool unsaved, bool moving) const {
    if (!unsaved || moving) return false;
    return !saved_once_ || now_us - last_save_us_ >= min_interval_us_;
  }
  // A save started now (whether it succeeded or not: a failing flash is not hammered either).
  void saved(std::uint64_t now_us) {
    saved_once_ = true;
    last_save_us_ = now_us;
  }

 private:
  std::uint64_t min_interval_us_;
  std::uint64_t last_save_us_ = 0;
  bool saved_once_ = false;
};

}  // namespace ftskill
