// firmware/core/normalised_wrench.hpp — the normalised wrench: the one type of the 6-vector every
// classifier and strategy of the board reads (docs/conventions.md, "Normalised wrench").
//
// fx, fy, fz, mx, my, mz in this order, each a Unorm in [0,1] against its full scale (clipped):
// 0.5 = zero, 1 = +full scale, 0 = -full scale. The F/T pipeline makes it (FtOutput::normalised),
// the fuzzy rules classify it, the knowledge base stores it, the controller averages and
// remembers it, and the Fuzzy ARTMAP takes its values (`v`) as its ARTa input. The default (and
// value-initialised) wrench is the zero wrench, all 0.5.
//
// Contract: indices 0..5 (operator[] does not check: an index is a compile-time axis or a loop
// bound of kAxes). Values above kUnormOne are the producer's contract violation; the classifiers
// check it. Cost: 12 bytes, trivially copyable.
#pragma once

#include <cstddef>

#include "core/unorm.hpp"

namespace ftskill {

struct NormalisedWrench {
  static constexpr std::size_t kAxes = 6;

  Unorm v[kAxes] = {kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf};

  constexpr Unorm& operator[](std::size_t i) { return v[i]; }
  constexpr const Unorm& operator[](std::size_t i) const { return v[i]; }
  static constexpr std::size_t size() { return kAxes; }
  constexpr Unorm* begin() { return v; }
  constexpr Unorm* end() { return v + kAxes; }
  constexpr const Unorm* begin() const { return v; }
  constexpr const Unorm* end() const { return v + kAxes; }
};

constexpr bool operator==(const NormalisedWrench& a, const NormalisedWrench& b) {
  for (std::size_t i = 0; i < NormalisedWrench::kAxes; ++i) {
    if (a.v[i] != b.v[i]) return false;
  }
  return true;
}
constexpr bool operator!=(const NormalisedWrench& a, const NormalisedWrench& b) { return !(a == b); }

}  // namespace ftskill
