// platform/wrench.hpp — a force/torque six-vector in SI units (N, N·m) with its time.
#pragma once

#include <cstdint>

namespace ftskill {

struct Wrench {
  float fx = 0, fy = 0, fz = 0;  // N
  float mx = 0, my = 0, mz = 0;  // N·m
  std::uint64_t timestamp_us = 0;
};

}  // namespace ftskill
