// platform/clock.hpp — monotonic time in microseconds since boot.
//
// Board: SysTick at 1 kHz plus the SysTick down-counter for the sub-millisecond part.
// Host: CLOCK_MONOTONIC, or a simulated clock that moves only when told (tests, simulation).
#pragma once

#include <cstdint>

namespace ftskill {

class Clock {
 public:
  // Monotonic, never decreasing; 64 bits do not wrap in the life of a board. O(1), no side effect.
  virtual std::uint64_t now_us() const = 0;

 protected:
  ~Clock() = default;
};

}  // namespace ftskill
