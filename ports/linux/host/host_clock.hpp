// ports/linux/host/host_clock.hpp — the host port's clocks.
//   MonotonicClock: CLOCK_MONOTONIC since construction (real time).
//   SimulatedClock: moves only when the program moves it (lockstep simulation, replay); runs are
//                   then deterministic and as fast as the CPU allows.
#pragma once

#include <cstdint>

#include "platform/clock.hpp"

namespace ftskill::host {

class MonotonicClock final : public Clock {
 public:
  MonotonicClock();
  std::uint64_t now_us() const override;
  // Sleep until the clock reads at least t_us (returns at once if already past).
  void sleep_until_us(std::uint64_t t_us) const;

 private:
  std::uint64_t origin_ns_;
};

class SimulatedClock final : public Clock {
 public:
  std::uint64_t now_us() const override { return now_us_; }
  // Move forward to t_us; a time in the past is ignored (the clock never goes back).
  void advance_to_us(std::uint64_t t_us) {
    if (t_us > now_us_) now_us_ = t_us;
  }
  void advance_by_us(std::uint64_t dt_us) { now_us_ += dt_us; }

 private:
  std::uint64_t now_us_ = 0;
};

}  // namespace ftskill::host
