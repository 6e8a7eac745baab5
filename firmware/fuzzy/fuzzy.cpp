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

}  // namespace

// Seed 000 §4.2.2, the membership code, branch for branch.
Membership fuzzify(Unorm x, Unorm neg_limit, Unorm med_limit) {
  FTSKILL_EXPECT(x <= kUnormOne && neg_limit < kUnormHalf && med_limit > kUnormHalf && med_limit <= kUnormOne);
  if (x < neg_limit) return {kUnormOne, 0, 0};
  if (x < kUnormHalf) {
    const Unorm neg = ratio(kUnormHalf - x, kUnormHalf - neg_limit);
    return {neg, static_cast<Unorm>(kUnormOne - neg), 0};
  }
  if (x <= med_limit) {
    const Unorm med = ratio(med_limit - x, med_limit - kUnormHalf);
    return {0, med, static_cast<Unorm>(kUnormOne - med)};
  }
  return {0, 0, kUnormOne};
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

void Classifier::fuzzify_all(const Pattern& p, Membership out[kComponentCount]) const {
  for (int i = kFx; i <= kFz; ++i) out[i] = fuzzify(p[i], thresholds_.force_neg, thresholds_.force_med);
  for (int i = kMx; i <= kMz; ++i) out[i] = fuzzify(p[i], thresholds_.moment_neg, thresholds_.moment_med);
}

void Classifier::activations(const Pattern& p, RuleSet rules, Unorm out[kRuleCount]) const {
  Membership m[kComponentCount];
  fuzzify_all(p, m);
  const Rule* table = rules_of(rules);
  for (int r = 0; r < kRuleCount; ++r) {
    Unorm a = kUnormOne;
    for (int i = 0; i < kComponentCount && a != 0; ++i) {
      const Term t = table[r].antecedent[i];
      if (t != Term::kAny) a = unorm_mul(a, m[i].of(t));  // seed 000: "AND" is the product
    }
    out[r] = a;
  }
}

Classification Classifier::classify(const Pattern& p, RuleSet rules) const {
  Unorm a[kRuleCount];
  activations(p, rules, a);
  int best = -1;
  Unorm best_value = 0;
  Unorm second = 0;
  for (int r = 0; r < kRuleCount; ++r) {
    if (a[r] > best_value) {  // strict: the first listed keeps a tie
      second = best_value;
      best_value = a[r];
      best = r;
    } else if (a[r] > second) {
      second = a[r];
    }
  }
  if (best < 0) return {MotionPrimitive::kNone, 0, 0, -1};
  return {rules_of(rules)[best].motion, best_value, second, static_cast<std::int8_t>(best)};
}

ChamferDecision decide_chamfer(const Pattern& p, const ChamferDecisionConfig& config) {
  for (Unorm v : p) FTSKILL_EXPECT(v <= kUnormOne);
  const Unorm force = unorm_max(deviation_from_zero(p[kFx]), deviation_from_zero(p[kFy]));
  const Unorm moment = unorm_max(deviation_from_zero(p[kMx]), deviation_from_zero(p[kMy]));
  const bool chamfered = (static_cast<std::uint32_t>(force) << kUnormShift) >=
                         static_cast<std::uint32_t>(config.force_to_moment_ratio) * moment;
  const bool conclusive = unorm_max(force, moment) >= config.min_deviation;
  return {chamfered ? RuleSet::kChamfered : RuleSet::kChamferless, conclusive, force, moment};
}

}  // namespace ftskill::fuzzy
