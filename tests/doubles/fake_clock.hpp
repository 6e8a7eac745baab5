// tests/doubles/fake_clock.hpp — a Clock that moves only when the test moves it.
#pragma once

#include <cstdint>

#include "platform/clock.hpp"

namespace ftskill::test {

class FakeClock final : public Clock {
 public:
  explicit FakeClock(std::uint64_t start_us = 0) : now_us_(start_us) {}
  std::uint64_t now_us() const override { return now_us_; }
  void advance_us(std::uint64_t us) { now_us_ += us; }
  void set_us(std::uint64_t us) { now_us_ = us; }

 private:
  std::uint64_t now_us_;
};

}  // namespace ftskill::test
