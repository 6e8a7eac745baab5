// The oracle test (docs/compliance.md, "Verification"): the board's evaluator against fuzzylite 6
// built as three engines chained through their crisp outputs (fuzzylite_chain.hpp), with the
// same terms, Minimum conjunction and Constant outputs under WeightedAverage. Seeded inputs over
// and beyond every input's range and on every breakpoint; each layer's output must agree within
// 1e-3 (the default table: within its proven bound), and each of the 75 rules must have fired.
// Then random tables (Ruspini terms with random peaks, random consequents and singletons) and a
// table with gaps, where no rule fires for some inputs and both give the no-rule output.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "fuzzylite_chain.hpp"
#include "quality/quality.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"

using namespace ftskill;
using namespace ftskill::quality;

namespace {

// fuzzylite's factories allocate singletons on first use: built during static initialisation,
// before CppUTest's leak checks start (docs/platform-facts.md, "fuzzylite 6").
bool g_factories = (fl::FactoryManager::instance(), true);

struct Drawn {
  StepInputs in;
  int kind;  // 0 uniform over and beyond the ranges, 1 on a breakpoint, 2 near a layer-1 corner
};

constexpr const char* kKindNames[3] = {"uniform", "on a breakpoint", "near a corner"};

// The seeded draw: half uniform over fy, fz in [-12, 12] N, z in [-2, 32] mm, dz in [-0.3, 2] mm
// (beyond every default peak); a quarter with each input on one of its terms' breakpoints,
// give or take 1e-4 of its range; a quarter with the forces near one force grade's peak and the
// depths near one progress grade's peak, so that every layer-2 pair of grades is reached.
Drawn draw(std::mt19937& rng, const RuleTable& t) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int kind = static_cast<int>(rng() % 4u) == 0 ? 1 : (static_cast<int>(rng() % 3u) == 0 ? 2 : 0);
  auto on_breakpoint = [&](const InputTerms& terms) {
    const Triangle& tr = terms.term[rng() % kGradeCount];
    const float p[3] = {tr.a, tr.b, tr.c};
    const float span = std::fabs(terms.term[kGradeCount - 1].b - terms.term[0].b);
    return p[rng() % 3u] + (u(rng) - 0.5f) * 2e-4f * span;
  };
  auto near_peak = [&](const InputTerms& terms, int g) {
    const float span = std::fabs(terms.term[kGradeCount - 1].b - terms.term[0].b);
    return terms.term[g].b + (u(rng) - 0.5f) * 0.3f * span / 4.0f;
  };
  Drawn d{{}, kind};
  const FuzzySystem& fa = t.system[kForces];
  const FuzzySystem& fb = t.system[kProgress];
  if (kind == 0) {
    d.in = {-12.0f + 24.0f * u(rng), -12.0f + 24.0f * u(rng), -2.0f + 34.0f * u(rng), -0.3f + 2.3f * u(rng)};
  } else if (kind == 1) {
    d.in = {on_breakpoint(fa.input[0]), on_breakpoint(fa.input[1]), on_breakpoint(fb.input[0]), on_breakpoint(fb.input[1])};
  } else {
    const int ga = static_cast<int>(rng() % kGradeCount), gb = static_cast<int>(rng() % kGradeCount);
    d.in = {near_peak(fa.input[0], ga), near_peak(fa.input[1], static_cast<int>(rng() % (ga + 1))),
            near_peak(fb.input[0], gb), near_peak(fb.input[1], gb)};
  }
  return d;
}

struct Agreement {
  double worst[kSystemCount] = {0, 0, 0};
  Drawn worst_input{};
  int fired[kSystemCount][kRulesPerSystem] = {};     // ours: w > 0
  int fl_fired[kSystemCount][kRulesPerSystem] = {};  // fuzzylite: activation degree > 0
  int per_kind[3] = {0, 0, 0};
  int no_rule = 0;
};

void compare(const RuleTable& t, oracle::FuzzyliteChain& fl_chain, const Drawn& d, Agreement& g) {
  const Evaluation e = evaluate(t, d.in);
  const auto r = fl_chain.evaluate(d.in.fy, d.in.fz, d.in.z, d.in.dz);
  const double diff[kSystemCount] = {std::fabs(e.a.value - r.a), std::fabs(e.b.value - r.b),
                                     std::fabs(e.score.value - r.quality)};
  for (int k = 0; k < kSystemCount; ++k) {
    if (!(diff[k] <= g.worst[k])) {
      g.worst[k] = std::isnan(diff[k]) ? 1e9 : diff[k];
      if (k == kScore) g.worst_input = d;
    }
  }
  const float x[kSystemCount][2] = {{std::fabs(d.in.fy), std::fabs(d.in.fz)}, {d.in.z, d.in.dz}, {e.a.value, e.b.value}};
  for (int k = 0; k < kSystemCount; ++k) {
    float w[kRulesPerSystem];
    rule_strengths(t.system[k], x[k][0], x[k][1], w);
    for (int n = 0; n < kRulesPerSystem; ++n) {
      if (w[n] > 0.0f) ++g.fired[k][n];
      if (fl_chain.activation(k, n) > 0.0) ++g.fl_fired[k][n];
    }
  }
  if (!e.a.fired || !e.b.fired || !e.score.fired) ++g.no_rule;
  ++g.per_kind[d.kind];
}

void print_input(const char* what, const Drawn& d) {
  std::printf("  %s: fy %.6f N, fz %.6f N, z %.6f mm, dz %.6f mm (%s)\n", what, static_cast<double>(d.in.fy),
              static_cast<double>(d.in.fz), static_cast<double>(d.in.z), static_cast<double>(d.in.dz), kKindNames[d.kind]);
}

// A random table: each input's peaks a sorted random draw over a random span (rising or
// falling), the feet on the neighbours' peaks; random consequents and singletons in [-1, 0].
RuleTable random_table(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  RuleTable t = kDefaultRules;
  t.revision = rng();
  for (int k = 0; k < kSystemCount; ++k) {
    FuzzySystem& s = t.system[k];
    for (int i = 0; i < 2; ++i) {
      const InputTerms& base = s.input[i];
      const float lo = std::fmin(base.term[0].b, base.term[4].b), hi = std::fmax(base.term[0].b, base.term[4].b);
      std::array<float, kGradeCount> p{};
      p[0] = lo;
      p[4] = hi;
      for (int g = 1; g < 4; ++g) p[static_cast<std::size_t>(g)] = lo + (hi - lo) * (0.1f + 0.8f * u(rng));
      std::sort(p.begin(), p.end());
      if (base.term[0].b > base.term[4].b) std::reverse(p.begin(), p.end());
      for (int g = 0; g < kGradeCount; ++g) {
        const float before = p[static_cast<std::size_t>(g == 0 ? 0 : g - 1)];
        const float after = p[static_cast<std::size_t>(g == 4 ? 4 : g + 1)];
        s.input[i].term[g] = default_table::between(before, p[static_cast<std::size_t>(g)], after);
      }
    }
    for (float& c : s.output) c = -u(rng);
    for (Grade& c : s.consequent) c = static_cast<Grade>(rng() % kGradeCount);
  }
  return t;
}

}  // namespace

// fuzzylite (re)allocates inside process(): that memory is the oracle's, so the group runs with
// CppUTest's leak-counting new/delete switched off.
TEST_GROUP(FuzzyliteOracle) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(FuzzyliteOracle, DefaultTableAgreesWithinItsBoundAndEveryRuleFires) {
  CHECK(g_factories);
  constexpr int kInputs = 120000;
  constexpr unsigned kSeed = 4;
  std::mt19937 rng(kSeed);
  oracle::FuzzyliteChain fl_chain(kDefaultRules);
  Agreement g;
  Drawn first[3];
  for (int n = 0; n < kInputs; ++n) {
    const Drawn d = draw(rng, kDefaultRules);
    if (n < 3) first[n] = d;
    compare(kDefaultRules, fl_chain, d, g);
  }
  std::printf("\nquality oracle: %d inputs drawn with std::mt19937 seed %u: %d uniform over fy, fz in [-12, 12] N, "
              "z in [-2, 32] mm, dz in [-0.3, 2] mm; %d on a breakpoint (+-1e-4 of the range); %d near a corner\n",
              kInputs, kSeed, g.per_kind[0], g.per_kind[1], g.per_kind[2]);
  print_input("first", first[0]);
  print_input("second", first[1]);
  print_input("third", first[2]);
  std::printf("  largest difference against fuzzylite: a %.3g, b %.3g, quality %.3g (bound %.3g, goal 1e-3)\n",
              g.worst[kForces], g.worst[kProgress], g.worst[kScore], kDefaultScoreErrorBound);
  print_input("at", g.worst_input);
  int never = 0;
  for (int k = 0; k < kSystemCount; ++k) {
    for (int n = 0; n < kRulesPerSystem; ++n) {
      if (g.fired[k][n] == 0 || g.fl_fired[k][n] == 0) {
        std::printf("  system %d rule R%d never fired\n", k, n + 1);
        ++never;
      }
    }
  }
  int least = kInputs;
  for (const auto& sys : g.fl_fired) least = std::min(least, *std::min_element(sys, sys + kRulesPerSystem));
  std::printf("  every one of the 75 rules fired; the least often %d times\n", least);
  LONGS_EQUAL(0, never);
  LONGS_EQUAL(0, g.no_rule);
  CHECK(g.worst[kForces] <= 1.3e-6);
  CHECK(g.worst[kProgress] <= 1.3e-6);
  CHECK(g.worst[kScore] <= kDefaultScoreErrorBound);
}

TEST(FuzzyliteOracle, RandomTablesAgreeWithin1e3) {
  constexpr int kTables = 20, kInputsPerTable = 5000;
  constexpr unsigned kSeed = 40;
  std::mt19937 rng(kSeed);
  double worst = 0;
  int fired_rules = 0;
  for (int n = 0; n < kTables; ++n) {
    const RuleTable t = random_table(rng);
    LONGS_EQUAL(static_cast<int>(TableRefusal::kNone), static_cast<int>(check_table(t)));
    oracle::FuzzyliteChain fl_chain(t);
    Agreement g;
    for (int i = 0; i < kInputsPerTable; ++i) compare(t, fl_chain, draw(rng, t), g);
    for (double w : g.worst) worst = std::max(worst, w);
    for (const auto& sys : g.fired) fired_rules += static_cast<int>(std::count_if(sys, sys + kRulesPerSystem, [](int c) { return c > 0; }));
  }
  std::printf("\nquality oracle, random tables: %d tables x %d inputs (std::mt19937 seed %u): largest difference %.3g; "
              "%d of %d rules fired\n",
              kTables, kInputsPerTable, kSeed, worst, fired_rules, kTables * kRuleCount);
  CHECK(worst < 1e-3);
}

TEST(FuzzyliteOracle, ATableWithGapsGivesTheNoRuleOutputOnBothSides) {
  RuleTable t = kDefaultRules;
  // Force G (peak 2.5) ends at 3 N, M (peak 5) starts at 4 N: no force term holds 3.2-3.8 N.
  for (int i = 0; i < 2; ++i) {
    t.system[kForces].input[i].term[1] = Triangle{0.0f, 2.5f, 3.0f};
    t.system[kForces].input[i].term[2] = Triangle{4.0f, 5.0f, 7.5f};
  }
  t.system[kForces].no_rule_output = -0.8f;
  oracle::FuzzyliteChain fl_chain(t);
  int no_rule = 0;
  double worst = 0;
  for (float fy = 3.2f; fy <= 3.8f; fy += 0.05f) {
    for (float fz : {0.5f, 3.5f, 6.0f}) {
      const Evaluation e = evaluate(t, StepInputs{fy, fz, 20.0f, 1.0f});
      const auto r = fl_chain.evaluate(fy, fz, 20.0, 1.0);
      if (!e.a.fired) ++no_rule;
      worst = std::max({worst, std::fabs(e.a.value - r.a), std::fabs(e.score.value - r.quality)});
    }
  }
  CHECK(no_rule > 0);
  CHECK(worst < 1e-5);
}
