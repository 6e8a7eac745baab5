#include "host/host_clock.hpp"

#include <ctime>

namespace ftskill::host {

namespace {
std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}
}  // namespace

MonotonicClock::MonotonicClock() : origin_ns_(monotonic_ns()) {}

std::uint64_t MonotonicClock::now_us() const { return (monotonic_ns() - origin_ns_) / 1000u; }

void MonotonicClock::sleep_until_us(std::uint64_t t_us) const {
  const std::uint64_t target_ns = origin_ns_ + t_us * 1000u;
  timespec ts{static_cast<time_t>(target_ns / 1000000000ull), static_cast<long>(target_ns % 1000000000ull)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace ftskill::host
