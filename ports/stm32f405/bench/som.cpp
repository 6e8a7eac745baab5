// Instructions for the self-organizing map's calls (firmware/som), on the board's capacity
// (32 x 32 units of 8 inputs, as the board image reserves it): one best match (the monitoring
// step) at the seed's 22 x 15 x 6 and at the full 32 x 32 x 8, one activation, and the training
// calls (start_update, one continue_update of 16 units, a whole update).
// Goal: a monitoring step at 22 x 15 x 6 under 5,000 instructions (docs/performance.md).
// Weights and samples are pseudo-random over the whole component range; the packed distance the
// board runs is checked against the scalar one first (selfcheck, required mismatches=0).
#include "som/som.hpp"

#include <cstdint>

#include "bench.hpp"
#include "core/text_writer.hpp"

using namespace ftskill;

namespace {

using Map = som::SelfOrganizingMap<32, 32, 8>;
Map g_map;
volatile std::uint32_t g_sink = 0;

struct Lcg {
  std::uint32_t state;
  std::uint32_t next() {
    state = state * 1664525u + 1013904223u;
    return state;
  }
  som::Component component() {
    return static_cast<som::Component>(static_cast<std::int32_t>((next() >> 8) % 32768u) + som::kComponentMin);
  }
};

void fill(Map& map, std::uint8_t w, std::uint8_t h, std::uint8_t n, Lcg& rng) {
  (void)map.reshape(som::Shape{w, h, n, som::Topology::kRect});
  for (int i = 0; i < map.units(); ++i) {
    Map::Input x{};
    for (int k = 0; k < n; ++k) x[k] = rng.component();
    (void)map.set_weights(static_cast<som::UnitIndex>(i), x);
  }
}

void print_count(const char* prefix, std::uint32_t v) {
  char buffer[96];
  TextWriter w(buffer, sizeof buffer);
  w.str(prefix).u64(v).str(" \n");
  bench::print_line(w.c_str());
}

// The board's packed distance against the scalar one, on random rows with many range edges.
void self_check() {
  Lcg rng{4242u};
  std::uint32_t mismatches = 0;
  for (int n = 0; n < 2000; ++n) {
    alignas(4) som::Component x[8], w[8];
    for (int i = 0; i < 8; ++i) {
      const std::uint32_t r = rng.next() >> 29;
      x[i] = r == 0 ? som::kComponentMin : (r == 1 ? som::kComponentMax : rng.component());
      const std::uint32_t q = rng.next() >> 29;
      w[i] = q == 0 ? som::kComponentMin : (q == 1 ? som::kComponentMax : rng.component());
    }
    if (som::detail::squared_distance_packed<3>(x, w) != som::detail::squared_distance_scalar<3>(x, w)) ++mismatches;
    if (som::detail::squared_distance_packed<4>(x, w) != som::detail::squared_distance_scalar<4>(x, w)) ++mismatches;
  }
  // The search loop (assembly on the board, two units an iteration) against a scalar
  // first-minimum search over the same map, at both shapes and at two with an odd number of
  // units (21 x 15 x 6, 31 x 31 x 7), with rows repeated (ties: the first must win) and samples
  // on units.
  const std::uint8_t shapes[4][3] = {{22, 15, 6}, {32, 32, 8}, {21, 15, 6}, {31, 31, 7}};
  for (const auto& shape : shapes) {
    const std::uint8_t w = shape[0], h = shape[1], n = shape[2];
    fill(g_map, w, h, n, rng);
    for (int i = 0; i < g_map.units(); i += 7) {
      Map::Input row{};
      for (int k = 0; k < n; ++k) row[k] = g_map.weights(static_cast<som::UnitIndex>(i / 2))[k];
      (void)g_map.set_weights(static_cast<som::UnitIndex>(i), row);
    }
    for (int t = 0; t < 200; ++t) {
      Map::Input x{};
      if (t % 4 == 0) {
        for (int k = 0; k < n; ++k) x[k] = g_map.weights(static_cast<som::UnitIndex>(t % g_map.units()))[k];
      } else {
        for (int k = 0; k < n; ++k) {
          const std::uint32_t r = rng.next() >> 29;
          x[k] = r == 0 ? som::kComponentMin : (r == 1 ? som::kComponentMax : rng.component());
        }
      }
      alignas(4) som::Component padded[8] = {};
      for (int k = 0; k < n; ++k) padded[k] = x[k];
      som::SquaredDistance best = ~som::SquaredDistance{0};
      int winner = 0;
      for (int i = 0; i < g_map.units(); ++i) {
        const som::Component* row = g_map.weights(static_cast<som::UnitIndex>(i));
        const som::SquaredDistance d = n <= 6 ? som::detail::squared_distance_scalar<3>(padded, row)
                                              : som::detail::squared_distance_scalar<4>(padded, row);
        if (d < best) {
          best = d;
          winner = i;
        }
      }
      const som::Match m = g_map.best_match(x);
      if (m.unit != winner || m.squared_distance != best) ++mismatches;
    }
  }
  print_count("bench som.selfcheck mismatches=", mismatches);
}

void measure_best_match(std::uint8_t w, std::uint8_t h, std::uint8_t n, const char* name) {
  Lcg rng{1000u + w};
  fill(g_map, w, h, n, rng);
  constexpr std::uint32_t kSamples = 32;
  Map::Input samples[kSamples];
  for (auto& s : samples) {
    for (int k = 0; k < 8; ++k) s[k] = k < n ? rng.component() : som::Component{0};
  }
  bench::Measure m;
  for (std::uint32_t i = 0; i < kSamples; ++i) g_sink = g_sink + g_map.best_match(samples[i]).unit;
  bench::report(name, m.instructions(), kSamples);
}

void measure_training() {
  Lcg rng{77u};
  fill(g_map, 22, 15, 6, rng);
  Map::Input x{};
  for (int k = 0; k < 6; ++k) x[k] = rng.component();
  {
    bench::Measure m;
    g_sink = g_sink + g_map.activation(1u << 26);
    bench::report("som.activation", m.instructions(), 1);
  }
  // Gaussian, radius 3: the box is 7 x 7 and more; one continue_update of 16 units.
  som::TrainingConfig c;
  c.enabled = true;
  c.neighbourhood = som::Neighbourhood::kGaussian;
  c.steps = 1000;
  c.alpha = 1638;
  c.radius_q16 = 3u * som::kRadiusOne;
  c.units_per_call = 16;
  (void)g_map.configure_training(c);
  {
    bench::Measure m;
    g_sink = g_sink + static_cast<std::uint32_t>(g_map.start_update(x));
    bench::report("som.start_update.22x15x6", m.instructions(), 1);
  }
  {
    bench::Measure m;
    g_sink = g_sink + g_map.continue_update().visited;
    bench::report("som.continue_update.16_units_gaussian.22x15x6", m.instructions(), 1);
  }
  while (!g_map.continue_update().done) {
  }
  c.neighbourhood = som::Neighbourhood::kBubble;
  c.radius_q16 = som::kRadiusOne;
  (void)g_map.configure_training(c);
  {
    bench::Measure m;
    g_sink = g_sink + static_cast<std::uint32_t>(g_map.train(x));
    bench::report("som.train.bubble_radius_1.22x15x6", m.instructions(), 1);
  }
}

}  // namespace

void bench_run() {
  self_check();
  measure_best_match(22, 15, 6, "som.best_match.22x15x6");
  measure_best_match(32, 32, 8, "som.best_match.32x32x8");
  measure_training();
}
