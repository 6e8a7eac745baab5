// Host benchmark (docs/performance.md, "Fuzzy classifier"): nanoseconds per classification of the board's fixed-point fuzzy
// classifier against fuzzylite 6 (the same rules, shapes and product conjunction) on the same
// inputs. Goal: the board code at least 20 times faster.
//
//   fuzzy_bench [--inputs N] [--rounds R] [--min-speedup X]
// Prints one line per contender and the ratio; exits 1 if the winners differ on any input outside
// a near-tie, or if the speed-up is below --min-speedup (default 0: no check).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "fuzzy/fuzzy.hpp"
#include "fuzzylite_engine.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace ftskill;

// ftskill's host contract handler is not linked here; the classifier never violates its contract
// on the inputs below (all <= 1.0), so this is unreachable.
}  // namespace

namespace ftskill {
[[noreturn]] void contract_violation(const char* file, int line) {
  std::fprintf(stderr, "contract violation at %s:%d\n", file, line);
  std::abort();
}
}  // namespace ftskill

int main(int argc, char** argv) {
  int inputs = 20000, rounds = 5;
  double min_speedup = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--inputs")) inputs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rounds")) rounds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--min-speedup")) min_speedup = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "fuzzy_bench: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (inputs <= 0 || rounds <= 0) {
    std::fprintf(stderr, "fuzzy_bench: --inputs and --rounds must be positive\n");
    return 2;
  }
  // Inputs: three in four near a random rule's prototype, one anywhere (as the oracle test).
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const fuzzy::Thresholds t = fuzzy::kDefaultThresholds;
  std::vector<NormalisedWrench> patterns(static_cast<std::size_t>(inputs));
  std::vector<std::array<double, 6>> doubles(static_cast<std::size_t>(inputs));
  for (std::size_t n = 0; n < patterns.size(); ++n) {
    const fuzzy::Rule& proto = fuzzy::kChamferedRules[rng() % fuzzy::kRuleCount];
    const bool anywhere = (rng() & 3u) == 0;
    for (std::size_t i = 0; i < 6; ++i) {
      const double lo = unorm_to_float(i < 3 ? t.force_neg : t.moment_neg), hi = unorm_to_float(i < 3 ? t.force_med : t.moment_med);
      const fuzzy::Term term = proto.antecedent[i];
      const double from = term == fuzzy::Term::kNeg ? lo - 0.05 : (term == fuzzy::Term::kMed ? lo : 0.5);
      const double to = term == fuzzy::Term::kNeg ? 0.5 : (term == fuzzy::Term::kMed ? hi : hi + 0.05);
      patterns[n][i] = unorm_from_float(static_cast<float>(anywhere ? u(rng) : from + (to - from) * u(rng)));
      doubles[n][i] = static_cast<double>(patterns[n][i]) / 32768.0;
    }
  }
  fuzzy::Classifier board;
  fuzzy::oracle::FuzzyliteClassifier fl_engine(false);
  fl_engine.set_limits(unorm_to_float(t.force_neg), unorm_to_float(t.force_med), unorm_to_float(t.moment_neg),
                       unorm_to_float(t.moment_med));

  // Agreement first (outside a near-tie), so the two are timed doing the same job.
  int disagreements = 0;
  for (std::size_t n = 0; n < patterns.size(); ++n) {
    const fuzzy::Classification k = board.classify(patterns[n], fuzzy::RuleSet::kChamfered);
    double act = 0;
    const int w = fl_engine.classify(doubles[n].data(), &act);
    const bool near_tie = static_cast<double>(k.activation - k.runner_up) <= 2.0 * fuzzy::kActivationErrorLsb;
    if (w != k.rule && !near_tie) ++disagreements;
  }

  // Interleaved rounds so that machine load hits both alike; the best round of each is reported.
  double best_board = 1e30, best_fl = 1e30;
  volatile int sink = 0;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    int acc = 0;
    for (const NormalisedWrench& p : patterns) acc += board.classify(p, fuzzy::RuleSet::kChamfered).rule;
    auto t1 = Clock::now();
    for (const auto& x : doubles) acc += fl_engine.classify(x.data());
    auto t2 = Clock::now();
    sink = sink + acc;
    best_board = std::min(best_board, std::chrono::duration<double, std::nano>(t1 - t0).count() / inputs);
    best_fl = std::min(best_fl, std::chrono::duration<double, std::nano>(t2 - t1).count() / inputs);
  }
  const double speedup = best_fl / best_board;
  std::printf("fuzzy.host board_fixed_point ns_per_classification=%.1f inputs=%d rounds=%d\n", best_board, inputs, rounds);
  std::printf("fuzzy.host fuzzylite6 ns_per_classification=%.1f inputs=%d rounds=%d\n", best_fl, inputs, rounds);
  std::printf("fuzzy.host speedup=%.1f (goal >= 20) disagreements=%d\n", speedup, disagreements);
  if (disagreements != 0) return 1;
  if (speedup < min_speedup) {
    std::printf("fuzzy.host speed-up below --min-speedup %.1f\n", min_speedup);
    return 1;
  }
  return 0;
}
