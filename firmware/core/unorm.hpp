// firmware/core/unorm.hpp — the one fixed-point family of ftskill: unsigned Q15 for values in [0,1].
//
// A Unorm is a std::uint16_t with 1.0 = 32768 (kUnormOne), so 0.5 = 16384 exactly and the
// resolution is 1/32768 (3.05e-5). It carries the normalised F/T components (0.5 = zero force,
// docs/conventions.md, "Normalised wrench"), fuzzy memberships and activations, and the ARTMAP inputs and weights.
// Products of two Unorms fit in 32 bits (<= 2^30); sums of up to 65536 products fit in 64 bits.
// Conversions clip to [0,1] and round to nearest; NaN becomes 0.
// Cost: every function is a few instructions, no integer division (the float conversions scale by 32768, a power of two).
#pragma once

#include <cstdint>

namespace ftskill {

using Unorm = std::uint16_t;

constexpr Unorm kUnormOne = 32768;
constexpr Unorm kUnormHalf = 16384;
constexpr int kUnormShift = 15;

constexpr Unorm unorm_from_float(float x) {
  if (!(x > 0.0f)) return 0;  // also NaN
  if (x >= 1.0f) return kUnormOne;
  return static_cast<Unorm>(x * static_cast<float>(kUnormOne) + 0.5f);
}

constexpr float unorm_to_float(Unorm u) { return static_cast<float>(u) / static_cast<float>(kUnormOne); }

// a * b, rounded to nearest.
constexpr Unorm unorm_mul(Unorm a, Unorm b) {
  return static_cast<Unorm>((static_cast<std::uint32_t>(a) * b + (1u << (kUnormShift - 1))) >> kUnormShift);
}

constexpr Unorm unorm_min(Unorm a, Unorm b) { return a < b ? a : b; }
constexpr Unorm unorm_max(Unorm a, Unorm b) { return a > b ? a : b; }
constexpr Unorm unorm_complement(Unorm a) { return static_cast<Unorm>(kUnormOne - (a > kUnormOne ? kUnormOne : a)); }

}  // namespace ftskill
