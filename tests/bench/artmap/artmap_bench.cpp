// Host nanoseconds for one Fuzzy ARTMAP prediction and one learning step at 16, 64 and 256
// committed categories (the network states of the QEMU benchmark). --quick: few repetitions.
// A learning step is timed as (restore copy + learn) minus (restore copy), so each trial starts
// from exactly N categories.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "artmap.hpp"  // ports/stm32f405/bench/artmap.hpp: the benchmark scenario

using namespace ftskill;
using namespace ftskill::bench_artmap;

namespace {

volatile std::uint32_t g_sink = 0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void measure_at(std::uint16_t categories, int repeats) {
  std::unique_ptr<Network> net(new Network());
  std::unique_ptr<Network> saved(new Network());
  Lcg grow_rng{12345u};
  grow(*net, categories, grow_rng);
  Lcg rng{777u + categories};
  struct Pair {
    Unorm p[6], m[6];
  };
  std::vector<Pair> pairs(64);
  for (auto& x : pairs) random_pair(rng, x.p, x.m);

  auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    for (const auto& x : pairs) g_sink = g_sink + net->predict(x.p).category_b;
  }
  const double predict_ns = 1e9 * seconds_since(t0) / (static_cast<double>(repeats) * pairs.size());

  *saved = *net;
  const int learn_repeats = repeats / 4 + 1;
  t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < learn_repeats; ++r) {
    for (const auto& x : pairs) {
      *net = *saved;
      g_sink = g_sink + static_cast<std::uint32_t>(net->learn(x.p, x.m));
    }
  }
  const double with_copy = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < learn_repeats; ++r) {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      *net = *saved;
      g_sink = g_sink + net->categories_a();
    }
  }
  const double copy_only = seconds_since(t0);
  const double learn_ns = 1e9 * (with_copy - copy_only) / (static_cast<double>(learn_repeats) * pairs.size());
  std::printf("bench artmap.predict.categories_%u ns_per_op=%.0f\n", categories, predict_ns);
  std::printf("bench artmap.learn.categories_%u ns_per_op=%.0f\n", categories, learn_ns < 0 ? 0.0 : learn_ns);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int repeats = quick ? 4 : 2000;
  for (std::uint16_t n : {16, 64, 256}) measure_at(n, repeats);
  return 0;
}
