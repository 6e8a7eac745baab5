// firmware/fuzzy/fuzzy.cpp — see fuzzy.hpp (the manual).
#include "fuzzy/fuzzy.hpp"

#include "core/contract.hpp"

namespace ftskill::fuzzy {

namespace {

// round(num * 1.0 / den) in Unorm, for 0 <= num <= den, den > 0: at most 0.5 LSB from the exact
// ratio, never above kUnormOne.
Unorm ratio(std::uint32_t num, std::uint32_t den) {
  return static_cast<Unorm>(((num << kUnormShift) + den / 2u) / den);
}

Unorm deviation_from_zero(Unorm x) {
  return x >= kUnormHalf ? static_cast<Unorm>(x - kUnormHalf) : static_cast<Unorm>(kUnormHalf - x);
}

// Seed 000 §4.2.2, the membership code, branch for branch. Writes neg, med, pos to g[0..3) and
// returns the bit mask of the terms that can be non-zero (bit 0 neg, 1 med, 2 pos). Limits are
// valid by the caller's contract (checked in fuzzify(), guaranteed by configure()).
inline std::uint32_t grade_of(Unorm x, Unorm neg_limit, Unorm med_limit, Unorm g[3]) {
  if (x < neg_limit) {
    g[0] = kUnormOne;
    g[1] = 0;
    g[2] = 0;
    return 0b001u;
  }
  if (x < kUnormHalf) {
    const Unorm neg = ratio(kUnormHalf - x, kUnormHalf - neg_limit);  // >= 2 LSB: never 0 here
    g[0] = neg;
    g[1] = static_cast<Unorm>(kUnormOne - neg);
    g[2] = 0;
    return g[1] != 0 ? 0b011u : 0b001u;
  }
  if (x == kUnormHalf) {  // zero: the common case of an unloaded axis, exactly med = 1
    g[0] = 0;
    g[1] = kUnormOne;
    g[2] = 0;
    return 0b010u;
  }
  if (x <= med_limit) {
    const Unorm med = ratio(med_limit - x, med_limit - kUnormHalf);
    g[0] = 0;
    g[1] = med;
    g[2] = static_cast<Unorm>(kUnormOne - med);  // x > 0.5: pos >= 2 LSB
    return med != 0 ? 0b110u : 0b100u;
  }
  g[0] = 0;
  g[1] = 0;
  g[2] = kUnormOne;
  return 0b100u;
}

}  // namespace

Membership fuzzify(Unorm x, Unorm neg_limit, Unorm med_limit) {
  FTSKILL_EXPECT(x <= kUnormOne && neg_limit < kUnormHalf && med_limit > kUnormHalf && med_limit <= kUnormOne);
  Unorm g[3];
  (void)grade_of(x, neg_limit, med_limit, g);
  return {g[0], g[1], g[2]};
}

bool parse_rule_set(const char* s, RuleSet& out) {
  for (RuleSet r : {RuleSet::kChamfered, RuleSet::kChamferless}) {
    const char* name = to_string(r);
    int k = 0;
    while (name[k] != '\0' && s[k] == name[k]) ++k;
    if (name[k] == '\0' && s[k] == '\0') {
      out = r;
      return true;
    }
  }
  return false;
}

Status Classifier::configure(const Thresholds& t) {
  if (!thresholds_valid(t)) return Status::kInvalidArgument;
  thresholds_ = t;
  return Status::kOk;
}

void Classifier::fuzzify_all(const NormalisedWrench& p, Membership out[kComponentCount]) const {
  for (int i = kFx; i <= kFz; ++i) out[i] = fuzzify(p[i], thresholds_.force_neg, thresholds_.force_med);
  for (int i = kMx; i <= kMz; ++i) out[i] = fuzzify(p[i], thresholds_.moment_neg, thresholds_.moment_med);
}

namespace {

// Each (input, term) pair has a slot: grade index 3 * input + term. A rule is its list of slots
// (the kAny inputs left out) and the bit mask of those slots; a rule can fire only when every one
// of its slots may be non-zero, which one mask test decides before any multiply.
struct CompiledRule {
  std::uint32_t mask;
  std::uint8_t slot[kComponentCount];
  std::uint8_t count;
};

constexpr CompiledRule compile(const Rule& r) {
  CompiledRule c{0, {0, 0, 0, 0, 0, 0}, 0};
  for (int i = 0; i < kComponentCount; ++i) {
    if (r.antecedent[i] == Term::kAny) continue;
    const int slot = 3 * i + static_cast<int>(r.antecedent[i]);
    c.mask |= 1u << slot;
    c.slot[c.count++] = static_cast<std::uint8_t>(slot);
  }
  return c;
}

struct CompiledSet {
  CompiledRule rule[kRuleCount];
};

constexpr CompiledSet compile_all(const Rule (&rules)[kRuleCount]) {
  CompiledSet s{};
  for (int r = 0; r < kRuleCount; ++r) s.rule[r] = compile(rules[r]);
  return s;
}

constexpr CompiledSet kCompiledChamfered = compile_all(kChamferedRules);
constexpr CompiledSet kCompiledChamferless = compile_all(kChamferlessRules);

struct Grades {
  Unorm value[3 * kComponentCount];
  std::uint32_t maybe_nonzero;
};

Grades grades_of(const NormalisedWrench& p, const Thresholds& t) {
  Grades g;
  g.maybe_nonzero = 0;
  for (int i = 0; i < kComponentCount; ++i) {
    FTSKILL_EXPECT(p[i] <= kUnormOne);
    const bool force = i < kMx;
    const std::uint32_t bits = grade_of(p[i], force ? t.force_neg : t.moment_neg, force ? t.force_med : t.moment_med,
                                        &g.value[3 * i]);
    g.maybe_nonzero |= bits << (3 * i);
  }
  return g;
}

// The product of the rule's memberships (seed 000: "AND" is the product), in input order.
Unorm activation_of(const CompiledRule& c, const Grades& g) {
  if ((c.mask & ~g.maybe_nonzero) != 0) return 0;
  Unorm a = g.value[c.slot[0]];
  for (int k = 1; k < c.count; ++k) a = unorm_mul(a, g.value[c.slot[k]]);
  return a;
}

const CompiledSet& compiled(RuleSet rules) { return rules == RuleSet::kChamfered ? kCompiledChamfered : kCompiledChamferless; }

}  // namespace

void Classifier::activations(const NormalisedWrench& p, RuleSet rules, Unorm out[kRuleCount]) const {
  const Grades g = grades_of(p, thresholds_);
  const CompiledSet& set = compiled(rules);
  for (int r = 0; r < kRuleCount; ++r) out[r] = activation_of(set.rule[r], g);
}

Classification Classifier::classify(const NormalisedWrench& p, RuleSet rules) const {
  const Grades g = grades_of(p, thresholds_);
  const CompiledSet& set = compiled(rules);
  int best = -1;
  Unorm best_value = 0;
  Unorm second = 0;
  for (int r = 0; r < kRuleCount; ++r) {
    const Unorm a = activation_of(set.rule[r], g);
    if (a > best_value) {  // strict: the first listed keeps a tie
      second = best_value;
      best_value = a;
      best = r;
    } else if (a > second) {
      second = a;
    }
  }
  if (best < 0) return {MotionPrimitive::kNone, 0, 0, -1};
  return {rules_of(rules)[best].motion, best_value, second, static_cast<std::int8_t>(best)};
}

ChamferDecision decide_chamfer(const NormalisedWrench& p, const ChamferDecisionConfig& config) {
  for (Unorm v : p) FTSKILL_EXPECT(v <= kUnormOne);
  const Unorm force = unorm_max(deviation_from_zero(p[kFx]), deviation_from_zero(p[kFy]));
  const Unorm moment = unorm_max(deviation_from_zero(p[kMx]), deviation_from_zero(p[kMy]));
  const bool chamfered = (static_cast<std::uint32_t>(force) << kUnormShift) >=
                         static_cast<std::uint32_t>(config.force_to_moment_ratio) * moment;
  const bool conclusive = unorm_max(force, moment) >= config.min_deviation;
  return {chamfered ? RuleSet::kChamfered : RuleSet::kChamferless, conclusive, force, moment};
}

}  // namespace ftskill::fuzzy
