// Instructions for one Fuzzy ARTMAP prediction and one learning step (firmware/artmap, the seed's
// 6 x 6 network with 256/16 categories) at 16, 64 and 256 committed ARTa categories.
// Goal: prediction under 20,000 instructions at 256 categories (docs/performance.md).
// A learning step is measured on a copy of the network restored before each trial, so every
// trial starts from exactly N categories; the pairs are new random ones (the usual case on line:
// ARTb resonates, ARTa searches with match tracking and often commits).
#include <cstdint>

#include "artmap.hpp"
#include "bench.hpp"
#include "stm32_flash/stm32_flash.hpp"

using namespace ftskill;
using namespace ftskill::bench_artmap;

// Compile the flash driver with the board's flags (nothing calls it: QEMU has no flash controller).
template class ftskill::stm32::Stm32Flash<ftskill::stm32::MmioBus>;

namespace {

Network g_net;
Network g_saved;
volatile std::uint32_t g_sink = 0;

void measure_at(std::uint16_t categories, const char* predict_name, const char* learn_name) {
  Lcg grow_rng{12345u};
  g_net.clear();
  grow(g_net, categories, grow_rng);
  constexpr std::uint32_t kPredictions = 64;
  Unorm patterns[kPredictions][6];
  Lcg rng{777u + categories};
  for (auto& p : patterns) {
    Unorm m[6];
    random_pair(rng, p, m);
  }
  std::uint64_t total = 0;
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kPredictions; ++i) g_sink = g_sink + g_net.predict(patterns[i]).category_b;
    total = m.instructions();
  }
  bench::report(predict_name, total, kPredictions);

  constexpr std::uint32_t kLearns = 16;
  g_saved = g_net;
  total = 0;
  for (std::uint32_t i = 0; i < kLearns; ++i) {
    Unorm p[6], mv[6];
    random_pair(rng, p, mv);
    bench::Measure m;
    const Status s = g_net.learn(p, mv);
    total += m.instructions();
    g_sink = g_sink + static_cast<std::uint32_t>(s);
    g_net = g_saved;
  }
  bench::report(learn_name, total, kLearns);
}

}  // namespace

// The packed |I ^ w| the board runs (UQSUB16) against the scalar one, on random vectors with
// many 0 and 1.0 components: the benchmark test requires mismatches=0.
void self_check() {
  Lcg rng{4242u};
  std::uint32_t mismatches = 0;
  for (int n = 0; n < 2000; ++n) {
    Unorm x[12], w[12];
    for (int i = 0; i < 12; ++i) {
      const std::uint32_t r = rng.next() >> 29;
      x[i] = r == 0 ? Unorm{0} : (r == 1 ? kUnormOne : rng.unorm());
      const std::uint32_t q = rng.next() >> 29;
      w[i] = q == 0 ? Unorm{0} : (q == 1 ? kUnormOne : rng.unorm());
    }
    if (artmap::detail::overlap_packed<12>(x, w) != artmap::detail::overlap_scalar<12>(x, w)) ++mismatches;
  }
  char line[64] = "bench artmap.selfcheck mismatches=";
  std::uint32_t len = 0;
  while (line[len] != '\0') ++len;
  char digits[12];
  int k = 0;
  do {
    digits[k++] = static_cast<char>('0' + mismatches % 10);
    mismatches /= 10;
  } while (mismatches != 0);
  while (k > 0) line[len++] = digits[--k];
  line[len++] = ' ';
  line[len++] = '\n';
  line[len] = '\0';
  bench::print_line(line);
}

void bench_run() {
  self_check();
  measure_at(16, "artmap.predict.categories_16", "artmap.learn.categories_16");
  measure_at(64, "artmap.predict.categories_64", "artmap.learn.categories_64");
  measure_at(256, "artmap.predict.categories_256", "artmap.learn.categories_256");
}
