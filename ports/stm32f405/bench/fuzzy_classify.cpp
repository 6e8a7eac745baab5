// Instruction counts of the fuzzy classifier (firmware/fuzzy) on the QEMU board image (docs/performance.md, "Fuzzy classifier":
// goal under 1,000 instructions a classification). Inputs are generated before counting starts:
// a mix near every rule's prototype (rules fire and compete), free space, and a chamfer contact.
#include <cstdint>

#include "bench.hpp"
#include "fuzzy/fuzzy.hpp"

namespace {

using namespace ftskill;

constexpr std::uint32_t kPatterns = 240;
NormalisedWrench g_patterns[kPatterns];
volatile std::int32_t g_sink;

std::uint32_t g_lcg = 12345u;
std::uint32_t next() {
  g_lcg = g_lcg * 1664525u + 1013904223u;
  return g_lcg >> 8;
}

// A value in [from, to] (Unorm), clipped to [0, 1].
Unorm between(std::int32_t from, std::int32_t to) {
  const std::int32_t v = from + static_cast<std::int32_t>(next() % static_cast<std::uint32_t>(to - from + 1));
  return static_cast<Unorm>(v < 0 ? 0 : (v > kUnormOne ? kUnormOne : v));
}

void make_patterns(const fuzzy::Thresholds& t) {
  for (std::uint32_t n = 0; n < kPatterns; ++n) {
    const fuzzy::Rule& proto = fuzzy::kChamferedRules[n % fuzzy::kRuleCount];
    for (int i = 0; i < fuzzy::kComponentCount; ++i) {
      const std::int32_t lo = i < 3 ? t.force_neg : t.moment_neg;
      const std::int32_t hi = i < 3 ? t.force_med : t.moment_med;
      const fuzzy::Term term = proto.antecedent[i];
      const std::int32_t from = term == fuzzy::Term::kNeg ? lo - 1638 : (term == fuzzy::Term::kMed ? lo : kUnormHalf);
      const std::int32_t to = term == fuzzy::Term::kNeg ? kUnormHalf : (term == fuzzy::Term::kMed ? hi : hi + 1638);
      g_patterns[n][static_cast<std::size_t>(i)] = between(from, to);
    }
  }
}

void measure(const char* name, const fuzzy::Classifier& c, fuzzy::RuleSet rules, const NormalisedWrench* p,
             std::uint32_t count, std::uint32_t repeat) {
  std::int32_t acc = 0;
  bench::Measure m;
  for (std::uint32_t r = 0; r < repeat; ++r) {
    for (std::uint32_t n = 0; n < count; ++n) acc += c.classify(p[n], rules).rule;
  }
  const std::uint32_t instructions = m.instructions();
  g_sink = acc;
  bench::report(name, instructions, count * repeat);
}

}  // namespace

void bench_run() {
  fuzzy::Classifier c;
  make_patterns(c.thresholds());
  measure("fuzzy.classify.chamfered_mixed", c, fuzzy::RuleSet::kChamfered, g_patterns, kPatterns, 1);
  measure("fuzzy.classify.chamferless_mixed", c, fuzzy::RuleSet::kChamferless, g_patterns, kPatterns, 1);
  const NormalisedWrench free_space{kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf};
  measure("fuzzy.classify.free_space", c, fuzzy::RuleSet::kChamfered, &free_space, 1, 100);
  // A chamfer contact of a peg at -x (tests/firmware/fuzzy/chamfer_contact_test.cpp's X+ pattern).
  const NormalisedWrench contact{20808, kUnormHalf, 24576, kUnormHalf, 18416, kUnormHalf};
  measure("fuzzy.classify.chamfer_contact", c, fuzzy::RuleSet::kChamfered, &contact, 1, 100);
  // The worst case by construction: every input on a ramp so that 6 rules (the most that can fire
  // together, tests/firmware/fuzzy) pass the mask test and multiply all their memberships.
  const NormalisedWrench worst_case{unorm_from_float(0.45f), unorm_from_float(0.45f), unorm_from_float(0.55f),
                                  unorm_from_float(0.525f), unorm_from_float(0.475f), unorm_from_float(0.475f)};
  measure("fuzzy.classify.worst_case", c, fuzzy::RuleSet::kChamfered, &worst_case, 1, 100);
  // The most expensive single classification among the mixed inputs, of either rule set.
  std::uint32_t worst = 0;
  std::int32_t acc = 0;
  for (fuzzy::RuleSet rules : {fuzzy::RuleSet::kChamfered, fuzzy::RuleSet::kChamferless}) {
    for (std::uint32_t n = 0; n < kPatterns; ++n) {
      bench::Measure one;
      acc += c.classify(g_patterns[n], rules).rule;
      const std::uint32_t i = one.instructions();
      worst = i > worst ? i : worst;
    }
  }
  bench::report("fuzzy.classify.worst_of_mixed", worst, 1);
  bench::Measure m;
  for (std::uint32_t n = 0; n < kPatterns; ++n) acc += static_cast<std::int32_t>(fuzzy::decide_chamfer(g_patterns[n]).rules);
  const std::uint32_t instructions = m.instructions();
  g_sink = acc;
  bench::report("fuzzy.decide_chamfer", instructions, kPatterns);
}
