// ports/stm32f405/bench/artmap.hpp — the network states both ARTMAP benchmarks measure
// (bench/artmap.cpp under QEMU, tests/bench/artmap on the host): the seed's network (I_a = I_b =
// 6, 256 ARTa / 16 ARTb categories, seed settings) grown with deterministic pseudo-random
// contact patterns and motion vectors until exactly N ARTa categories are committed.
#pragma once

#include <cstdint>

#include "artmap/artmap.hpp"
#include "core/motion.hpp"

namespace ftskill::bench_artmap {

using Network = artmap::FuzzyArtmap<6, 256, 16>;

struct Lcg {
  std::uint32_t state;
  std::uint32_t next() {
    state = state * 1664525u + 1013904223u;
    return state;
  }
  Unorm unorm() { return static_cast<Unorm>((next() >> 8) % (kUnormOne + 1u)); }
};

inline void random_pair(Lcg& rng, Unorm (&pattern)[6], Unorm (&motion)[6]) {
  for (Unorm& x : pattern) x = rng.unorm();
  motion_vector(static_cast<MotionPrimitive>((rng.next() >> 16) % kMotionPrimitiveCount), motion);
}

// Learn pairs until `categories` ARTa categories exist (each learn adds at most one).
inline void grow(Network& net, std::uint16_t categories, Lcg& rng) {
  while (net.categories_a() < categories) {
    Unorm p[6], m[6];
    random_pair(rng, p, m);
    (void)net.learn(p, m);
  }
}

}  // namespace ftskill::bench_artmap
