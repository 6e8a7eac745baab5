// tests/firmware/som/som_test_data.hpp — what both SOM suites use: a generator that gives the
// same numbers on every platform (std::mt19937's output is fixed by the standard; the mapping to
// ranges is ours, as std:: distributions differ between libraries), data with clusters, and the
// conversions between the map's components and the reference's doubles (full scales).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "som/som.hpp"

namespace ftskill::test {

class SomRng {
 public:
  explicit SomRng(std::uint32_t seed) : engine_(seed) {}
  // Uniform in [lo, hi].
  int between(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1u;
    return lo + static_cast<int>((static_cast<std::uint64_t>(engine_()) * span) >> 32);
  }
  som::Component component() { return static_cast<som::Component>(between(som::kComponentMin, som::kComponentMax)); }
  double uniform() { return engine_() / 4294967296.0; }

 private:
  std::mt19937 engine_;
};

inline som::Component clip(int v) {
  return static_cast<som::Component>(v < som::kComponentMin ? som::kComponentMin
                                                            : (v > som::kComponentMax ? som::kComponentMax : v));
}

// A labelled sample: components and the class of the cluster it was drawn from.
struct SomSample {
  std::vector<som::Component> x;
  int label = 0;
};

// `count` samples from `clusters` clusters in `dim` dimensions: centres (drawn from centre_seed)
// uniform within +-0.6 of a full scale, each component spread uniformly by +-spread LSB around
// its centre (drawn from sample_seed: the same centres with another sample seed give held-out data).
inline std::vector<SomSample> clustered(int count, int clusters, int dim, int spread, std::uint32_t centre_seed,
                                        std::uint32_t sample_seed) {
  SomRng centres(centre_seed);
  std::vector<std::vector<int>> centre(static_cast<std::size_t>(clusters), std::vector<int>(static_cast<std::size_t>(dim)));
  for (auto& c : centre) {
    for (auto& v : c) v = centres.between(-9830, 9830);
  }
  SomRng rng(sample_seed);
  std::vector<SomSample> out(static_cast<std::size_t>(count));
  for (auto& s : out) {
    s.label = rng.between(0, clusters - 1);
    for (int k = 0; k < dim; ++k) {
      s.x.push_back(clip(centre[static_cast<std::size_t>(s.label)][static_cast<std::size_t>(k)] + rng.between(-spread, spread)));
    }
  }
  return out;
}

// Every unit of `map` gets weights uniform over the whole component range. False when the map
// refused one (it must not: every value is in range).
template <typename M>
bool random_weights(M& map, SomRng& rng) {
  bool all = true;
  for (int i = 0; i < map.units(); ++i) {
    typename M::Input w = {};
    for (int k = 0; k < map.inputs(); ++k) w[k] = rng.component();
    all = all && ok(map.set_weights(static_cast<som::UnitIndex>(i), w));
  }
  return all;
}

template <int N>
void to_input(const std::vector<som::Component>& v, som::Component (&out)[N]) {
  for (int k = 0; k < N; ++k) out[k] = k < static_cast<int>(v.size()) ? v[static_cast<std::size_t>(k)] : som::Component{0};
}

inline std::vector<double> to_full_scales(const std::vector<som::Component>& v) {
  std::vector<double> out;
  for (som::Component c : v) out.push_back(c / static_cast<double>(som::kFullScale));
  return out;
}

}  // namespace ftskill::test
