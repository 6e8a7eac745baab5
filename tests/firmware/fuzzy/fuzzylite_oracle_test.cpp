// The oracle test (docs/fuzzy.md, "5. Verification"): the board's fixed-point classifier against fuzzylite 6 built with the
// same membership shapes and the AlgebraicProduct conjunction, over 200,000 random inputs (random
// limits too): every activation within 1e-3, and the same winning rule except for ties (top two
// within the fixed-point resolution, 2 x kActivationErrorLsb) and activations below 1e-6, which
// are counted and printed.
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "fuzzylite_engine.hpp"
#include "fuzzy/fuzzy.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill;
using namespace ftskill::fuzzy;

namespace {

// Built during static initialisation, before CppUTest's leak checks start: fuzzylite's factories
// allocate singletons on first use (docs/platform-facts.md, "fuzzylite 6").
oracle::FuzzyliteClassifier& oracle_for(RuleSet r) {
  // Never destroyed: their memory may come from either side of CppUTest's new/delete switch below.
  static auto* chamfered = new oracle::FuzzyliteClassifier(false);
  static auto* chamferless = new oracle::FuzzyliteClassifier(true);
  return r == RuleSet::kChamfered ? *chamfered : *chamferless;
}
// One inference each as well: fuzzylite allocates its output's buffer of activated terms on the first.
bool build_oracles() {
  fl::FactoryManager::instance();
  const double free_space[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  std::array<double, 12> a{};
  oracle_for(RuleSet::kChamfered).activations(free_space, a);
  oracle_for(RuleSet::kChamferless).activations(free_space, a);
  return true;
}
const bool g_oracles_built = build_oracles();

double to_double(Unorm u) { return static_cast<double>(u) / 32768.0; }

}  // namespace

// fuzzylite (re)allocates its output's buffers inside process(): that memory is the oracle's, so
// the group runs with CppUTest's leak-counting new/delete switched off.
TEST_GROUP(FuzzyliteOracle) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(FuzzyliteOracle, WinnerAndActivationsMatchFuzzyliteOnRandomInputs) {
  CHECK(g_oracles_built);
  constexpr int kInputs = 200000;
  constexpr double kResolution = 2.0 * kActivationErrorLsb / 32768.0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Classifier board;
  Thresholds t = kDefaultThresholds;
  int compared = 0, ties = 0, below = 0, mismatches = 0, activation_failures = 0;
  double worst = 0;
  for (int n = 0; n < kInputs; ++n) {
    if (n % 1000 == 0) {  // new limits every 1000 inputs
      t = {unorm_from_float(static_cast<float>(0.30 + 0.19 * u(rng))), unorm_from_float(static_cast<float>(0.51 + 0.19 * u(rng))),
           unorm_from_float(static_cast<float>(0.30 + 0.19 * u(rng))), unorm_from_float(static_cast<float>(0.51 + 0.19 * u(rng)))};
      CHECK(ok(board.configure(t)));
      for (RuleSet r : {RuleSet::kChamfered, RuleSet::kChamferless}) {
        oracle_for(r).set_limits(to_double(t.force_neg), to_double(t.force_med), to_double(t.moment_neg),
                                 to_double(t.moment_med));
      }
    }
    const RuleSet rules = (n % 4 == 3) ? RuleSet::kChamferless : RuleSet::kChamfered;
    // One input in eight anywhere in [0,1], the others near a random rule's prototype so that rules compete.
    const Rule& proto = kChamferedRules[rng() % kRuleCount];
    const bool anywhere = (rng() & 7u) == 0;
    NormalisedWrench p{};
    double x[6];
    for (int i = 0; i < 6; ++i) {
      const double lo = to_double(i < 3 ? t.force_neg : t.moment_neg), hi = to_double(i < 3 ? t.force_med : t.moment_med);
      const Term term = proto.antecedent[i];
      const double from = term == Term::kNeg ? lo - 0.05 : (term == Term::kMed ? lo : 0.5);
      const double to = term == Term::kNeg ? 0.5 : (term == Term::kMed ? hi : hi + 0.05);
      p[static_cast<std::size_t>(i)] = unorm_from_float(static_cast<float>(anywhere ? u(rng) : from + (to - from) * u(rng)));
      x[i] = to_double(p[static_cast<std::size_t>(i)]);
    }
    std::array<double, 12> fl_a{};
    oracle_for(rules).activations(x, fl_a);
    Unorm a[kRuleCount];
    board.activations(p, rules, a);
    for (int r = 0; r < kRuleCount; ++r) {
      const double e = std::abs(to_double(a[r]) - fl_a[static_cast<std::size_t>(r)]);
      if (e > worst) worst = e;
      if (e > 1e-3) ++activation_failures;
    }
    // fuzzylite's winner: maximum, first on a tie, activations below 1e-6 are zero.
    int fw = -1;
    double best = 0, second = 0;
    for (int r = 0; r < kRuleCount; ++r) {
      const double v = fl_a[static_cast<std::size_t>(r)] < 1e-6 ? 0.0 : fl_a[static_cast<std::size_t>(r)];
      if (v > best) {
        second = best;
        best = v;
        fw = r;
      } else if (v > second) {
        second = v;
      }
    }
    const Classification k = board.classify(p, rules);
    if (fw < 0) {
      ++below;
      continue;
    }
    if (best - second <= kResolution) {
      ++ties;
      continue;
    }
    ++compared;
    if (k.rule != fw) ++mismatches;
  }
  std::printf("\n  fuzzylite oracle: %d inputs, %d winners compared, %d mismatches, %d ties (margin <= %.2e) and "
              "%d with no activation >= 1e-6 excepted; worst activation difference %.2e (limit 1e-3)\n",
              kInputs, compared, mismatches, ties, kResolution, below, worst);
  LONGS_EQUAL(0, mismatches);
  LONGS_EQUAL(0, activation_failures);
  CHECK(compared >= 100000);
}

TEST(FuzzyliteOracle, TheSeedsExampleContactsAgreeExactly) {
  Classifier board;
  const NormalisedWrench free_space{kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf};
  const double x[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  oracle_for(RuleSet::kChamfered).set_limits(to_double(kDefaultThresholds.force_neg), to_double(kDefaultThresholds.force_med),
                                             to_double(kDefaultThresholds.moment_neg), to_double(kDefaultThresholds.moment_med));
  double activation = 0;
  LONGS_EQUAL(oracle_for(RuleSet::kChamfered).classify(x, &activation), board.classify(free_space, RuleSet::kChamfered).rule);
  DOUBLES_EQUAL(1.0, activation, 1e-12);
}
