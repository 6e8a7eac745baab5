// firmware/secf/integer_sqrt.hpp — floor(sqrt(x)) for the classifier's direction and the
// supervisor's force magnitudes: bit by bit, at most half the bits of x iterations, no division. O(1).
#pragma once

#include <cstdint>

namespace ftskill::secf {

// U: std::uint32_t (16 iterations, 32-bit arithmetic, what the classifier's per-period budget
// needs) or std::uint64_t.
template <typename U>
std::uint32_t integer_sqrt(U x) {
  U r = 0;
  U bit = static_cast<U>(U{1} << (8 * sizeof(U) - 2));
  while (bit > x) bit >>= 2;
  while (bit != 0) {
    if (x >= r + bit) {
      x -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<std::uint32_t>(r);
}

}  // namespace ftskill::secf
