// Tests of firmware/fuzzy against seed 000 §4.2.2 and against the double reference.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "fuzzy/fuzzy.hpp"
#include "fuzzy_reference.hpp"
#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::fuzzy;

namespace {

constexpr double kLsb = 1.0 / 32768.0;

double to_double(Unorm u) { return static_cast<double>(u) / 32768.0; }

NormalisedWrench neutral() { return {kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf}; }

reference::Limits limits_of(const Thresholds& t) {
  return {to_double(t.force_neg), to_double(t.force_med), to_double(t.moment_neg), to_double(t.moment_med)};
}

}  // namespace

TEST_GROUP(Membership){};

TEST(Membership, BelowTheNegativeLimitIsFullyNegative) {
  const Membership m = fuzzify(unorm_from_float(0.2f), unorm_from_float(0.4f), unorm_from_float(0.6f));
  LONGS_EQUAL(kUnormOne, m.neg);
  LONGS_EQUAL(0, m.med);
  LONGS_EQUAL(0, m.pos);
}

TEST(Membership, AboveTheMediumLimitIsFullyPositive) {
  const Membership m = fuzzify(unorm_from_float(0.9f), unorm_from_float(0.4f), unorm_from_float(0.6f));
  LONGS_EQUAL(0, m.neg);
  LONGS_EQUAL(0, m.med);
  LONGS_EQUAL(kUnormOne, m.pos);
}

TEST(Membership, HalfIsZeroAndFullyMedium) {
  const Membership m = fuzzify(kUnormHalf, unorm_from_float(0.4f), unorm_from_float(0.6f));
  LONGS_EQUAL(0, m.neg);
  LONGS_EQUAL(kUnormOne, m.med);
  LONGS_EQUAL(0, m.pos);
}

TEST(Membership, AtTheLimitsTheSeedsBranchesGiveTheShoulderValue) {
  // x == m_fneg falls in the seed's second branch: neg = 1, med = 0; x == m_fmed in the third: pos = 1.
  const Unorm lo = unorm_from_float(0.4f), hi = unorm_from_float(0.6f);
  LONGS_EQUAL(kUnormOne, fuzzify(lo, lo, hi).neg);
  LONGS_EQUAL(0, fuzzify(lo, lo, hi).med);
  LONGS_EQUAL(kUnormOne, fuzzify(hi, lo, hi).pos);
  LONGS_EQUAL(0, fuzzify(hi, lo, hi).med);
}

TEST(Membership, RampsAreLinearBetweenTheLimits) {
  // A quarter of the way from m_fneg to 0.5: neg 0.75, med 0.25 (seed: (0.5 - x)/(0.5 - m_fneg)).
  // Limits 0.5 -/+ 4096 LSB, so the quarter points are exact.
  const Unorm lo = kUnormHalf - 4096, hi = kUnormHalf + 3072;
  const Membership a = fuzzify(kUnormHalf - 3072, lo, hi);  // a quarter of the way from m_fneg
  LONGS_EQUAL(kUnormOne * 3 / 4, a.neg);
  LONGS_EQUAL(kUnormOne / 4, a.med);
  LONGS_EQUAL(0, a.pos);
  // Two thirds of the way from 0.5 to m_fmed: med 1/3, pos 2/3 (rounded to nearest).
  const Membership b = fuzzify(kUnormHalf + 2048, lo, hi);
  LONGS_EQUAL(10923, b.med);  // 32768 / 3 = 10922.67
  LONGS_EQUAL(kUnormOne - 10923, b.pos);
}

TEST(Membership, EveryInputIsWithinHalfAnLsbOfTheSeedsCode) {
  const Unorm lo = unorm_from_float(0.37f), hi = unorm_from_float(0.58f);
  for (std::uint32_t x = 0; x <= kUnormOne; ++x) {
    const Membership m = fuzzify(static_cast<Unorm>(x), lo, hi);
    const reference::Membership r = reference::fuzzify(to_double(static_cast<Unorm>(x)), to_double(lo), to_double(hi));
    CHECK(std::abs(to_double(m.neg) - r.neg) <= 0.5 * kLsb + 1e-12);
    CHECK(std::abs(to_double(m.med) - r.med) <= 0.5 * kLsb + 1e-12);
    CHECK(std::abs(to_double(m.pos) - r.pos) <= 0.5 * kLsb + 1e-12);
  }
}

TEST(Membership, AnInputAboveOneIsAContractViolation) {
  test::expect_contract_violation();
  (void)fuzzify(static_cast<Unorm>(kUnormOne + 1), unorm_from_float(0.4f), unorm_from_float(0.6f));
}

TEST_GROUP(Rules){};

TEST(Rules, ChamferedRulesAreTheSeedsFormulasInTheSeedsOrder) {
  for (int r = 0; r < kRuleCount; ++r) {
    LONGS_EQUAL(r, static_cast<int>(kChamferedRules[r].motion));
    // The formula's name ("X+Y- = ...") is the primitive's spelling.
    const std::string formula = reference::seed_formulas()[static_cast<std::size_t>(r)];
    STRCMP_EQUAL(to_string(kChamferedRules[r].motion), formula.substr(0, formula.find(' ')).c_str());
    for (int i = 0; i < kComponentCount; ++i) {
      LONGS_EQUAL(reference::formula_term(static_cast<std::size_t>(r), i), static_cast<int>(kChamferedRules[r].antecedent[i]));
    }
  }
}

TEST(Rules, ChamferlessRulesDropOnlyTheLateralForces) {
  for (int r = 0; r < kRuleCount; ++r) {
    CHECK(kChamferlessRules[r].antecedent[kFx] == Term::kAny);
    CHECK(kChamferlessRules[r].antecedent[kFy] == Term::kAny);
    for (int i = kFz; i < kComponentCount; ++i) CHECK(kChamferlessRules[r].antecedent[i] == kChamferedRules[r].antecedent[i]);
    CHECK(kChamferlessRules[r].motion == kChamferedRules[r].motion);
  }
}

TEST(Rules, RuleSetNamesRoundTrip) {
  RuleSet r = RuleSet::kChamfered;
  CHECK(parse_rule_set("chamferless", r));
  CHECK(r == RuleSet::kChamferless);
  CHECK(parse_rule_set("chamfered", r));
  CHECK(r == RuleSet::kChamfered);
  CHECK_FALSE(parse_rule_set("chamfer", r));
  CHECK_FALSE(parse_rule_set("chamferedx", r));
}

TEST_GROUP(Classifier) {
  Classifier c;
  // Limits with even spans, so the midpoints below have memberships of exactly 0.5.
  void use_exact_limits() {
    CHECK(ok(c.configure({kUnormHalf - 3276, kUnormHalf + 3276, kUnormHalf - 1638, kUnormHalf + 1638})));
  }
  NormalisedWrench x_plus_halfway() {
    NormalisedWrench p = neutral();
    p[kFx] = kUnormHalf + 1638;  // pos 0.5, med 0.5
    p[kFz] = kUnormOne;          // pos 1
    p[kMy] = kUnormHalf + 819;   // pos 0.5, med 0.5
    return p;
  }
};

TEST(Classifier, FreeSpaceIsZMinusAtFullActivation) {
  const Classification k = c.classify(neutral(), RuleSet::kChamfered);
  CHECK(k.motion == MotionPrimitive::kZMinus);
  LONGS_EQUAL(kUnormOne, k.activation);
  LONGS_EQUAL(0, k.runner_up);
}

TEST(Classifier, ActivationIsTheProductOfTheAntecedentMemberships) {
  use_exact_limits();
  Unorm a[kRuleCount];
  c.activations(x_plus_halfway(), RuleSet::kChamfered, a);
  LONGS_EQUAL(kUnormOne / 4, a[0]);  // X+ = 0.5 (Fx pos) * 1 * 1 * 1 * 0.5 (My pos) * 1
  LONGS_EQUAL(kUnormOne / 4, a[4]);  // Z+ = 0.5 (Fx med) * 0.5 (My med)
  LONGS_EQUAL(0, a[5]);              // Z- needs Fz med
  LONGS_EQUAL(0, a[1]);              // X- needs Fx neg
}

TEST(Classifier, MaximumWinsAndATieGoesToTheRuleListedFirst) {
  use_exact_limits();
  NormalisedWrench p = x_plus_halfway();
  const Classification k = c.classify(p, RuleSet::kChamfered);  // X+ and Z+ tie at 0.25
  CHECK(k.motion == MotionPrimitive::kXPlus);
  LONGS_EQUAL(k.activation, k.runner_up);
  p[kMy] = kUnormHalf + 1200;  // now X+ clearly ahead
  const Classification k2 = c.classify(p, RuleSet::kChamfered);
  CHECK(k2.motion == MotionPrimitive::kXPlus);
  CHECK(k2.activation > k2.runner_up);
}

TEST(Classifier, NoRuleFiredIsAnExplicitAnswer) {
  // Fx pos with My neg and Fz pos: no rule pairs them, every activation is 0.
  NormalisedWrench p = neutral();
  p[kFx] = kUnormOne;
  p[kFz] = kUnormOne;
  p[kMy] = 0;
  const Classification k = c.classify(p, RuleSet::kChamfered);
  CHECK(k.motion == MotionPrimitive::kNone);
  LONGS_EQUAL(0, k.activation);
  LONGS_EQUAL(-1, k.rule);
}

TEST(Classifier, ChamferlessRulesIgnoreLateralForces) {
  // A chamferless contact: Fz pos, My pos and an arbitrary Fx: X+ regardless of Fx.
  NormalisedWrench p = neutral();
  p[kFz] = kUnormOne;
  p[kMy] = kUnormOne;
  for (Unorm fx : {Unorm{0}, kUnormHalf, kUnormOne}) {
    p[kFx] = fx;
    const Classification k = c.classify(p, RuleSet::kChamferless);
    CHECK(k.motion == MotionPrimitive::kXPlus);
    LONGS_EQUAL(kUnormOne, k.activation);
  }
  p[kFx] = 0;
  CHECK(c.classify(p, RuleSet::kChamfered).motion == MotionPrimitive::kNone);
}

TEST(Classifier, ForcesAndMomentsUseTheirOwnLimits) {
  NormalisedWrench p = neutral();
  p[kFz] = kUnormOne;
  p[kMz] = unorm_from_float(0.57f);
  p[kFx] = unorm_from_float(0.57f);
  CHECK(ok(c.configure({unorm_from_float(0.4f), unorm_from_float(0.6f), unorm_from_float(0.45f), unorm_from_float(0.55f)})));
  Membership m[kComponentCount];
  c.fuzzify_all(p, m);
  LONGS_EQUAL(kUnormOne, m[kMz].pos);    // moment limit 0.55 passed
  CHECK(m[kFx].pos < kUnormOne);         // force limit 0.6 not
  CHECK(m[kFx].med > 0);
}

TEST(Classifier, InvalidThresholdsAreRefusedAndTheOldOnesKept) {
  const Thresholds before = c.thresholds();
  CHECK(c.configure({kUnormHalf, unorm_from_float(0.6f), unorm_from_float(0.45f), unorm_from_float(0.55f)}) ==
        Status::kInvalidArgument);
  CHECK(c.configure({unorm_from_float(0.4f), kUnormHalf, unorm_from_float(0.45f), unorm_from_float(0.55f)}) ==
        Status::kInvalidArgument);
  CHECK(c.configure({unorm_from_float(0.4f), unorm_from_float(0.6f), unorm_from_float(0.45f),
                     static_cast<Unorm>(kUnormOne + 1)}) == Status::kInvalidArgument);
  LONGS_EQUAL(before.force_neg, c.thresholds().force_neg);
  LONGS_EQUAL(before.moment_med, c.thresholds().moment_med);
}

// Fixed point against the double reference over random inputs and random limits: every activation
// within kActivationErrorLsb, and the same winner whenever the reference's top two differ by more
// than twice that bound (the fixed-point resolution of a decision).
TEST(Classifier, FixedPointAgreesWithTheDoubleReference) {
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> coin(0, 2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, near_ties = 0, none = 0, most_firing = 0;
  double worst = 0;
  for (int n = 0; n < 200000; ++n) {
    const Thresholds t{unorm_from_float(static_cast<float>(0.30 + 0.19 * u(rng))),
                       unorm_from_float(static_cast<float>(0.51 + 0.19 * u(rng))),
                       unorm_from_float(static_cast<float>(0.30 + 0.19 * u(rng))),
                       unorm_from_float(static_cast<float>(0.51 + 0.19 * u(rng)))};
    CHECK(ok(c.configure(t)));
    NormalisedWrench p{};
    double x[6];
    // Most inputs near a random rule's prototype (so that rules fire and compete), some anywhere.
    const auto& proto = reference::term_table()[static_cast<std::size_t>(rng() % 12)];
    const bool anywhere = coin(rng) == 0;
    for (int i = 0; i < 6; ++i) {
      const double lo = i < 3 ? to_double(t.force_neg) : to_double(t.moment_neg);
      const double hi = i < 3 ? to_double(t.force_med) : to_double(t.moment_med);
      const int term = proto[static_cast<std::size_t>(i)];
      const double from = term == 0 ? lo - 0.05 : (term == 1 ? lo : 0.5);
      const double to = term == 0 ? 0.5 : (term == 1 ? hi : hi + 0.05);
      const double v = anywhere ? u(rng) : from + (to - from) * u(rng);
      p[static_cast<std::size_t>(i)] = unorm_from_float(static_cast<float>(v));
      x[i] = to_double(p[static_cast<std::size_t>(i)]);
    }
    const RuleSet rs = (n & 1) ? RuleSet::kChamferless : RuleSet::kChamfered;
    Unorm a[kRuleCount];
    c.activations(p, rs, a);
    const auto ref = reference::activations(x, limits_of(t), rs == RuleSet::kChamferless);
    int firing = 0;
    for (double v : ref) firing += v > 0 ? 1 : 0;
    if (firing > most_firing) most_firing = firing;
    for (int r = 0; r < kRuleCount; ++r) {
      const double e = std::abs(to_double(a[r]) - ref[static_cast<std::size_t>(r)]) / kLsb;
      if (e > worst) worst = e;
    }
    double second = 0;
    const int rw = reference::winner(ref, &second);
    const Classification k = c.classify(p, rs);
    if (rw < 0 || ref[static_cast<std::size_t>(rw)] < 2 * kActivationErrorLsb * kLsb) {
      ++none;
      if (rw < 0) CHECK(k.motion == MotionPrimitive::kNone);
      continue;
    }
    if (ref[static_cast<std::size_t>(rw)] - second <= 2 * kActivationErrorLsb * kLsb) {
      ++near_ties;
      continue;
    }
    ++compared;
    LONGS_EQUAL(rw, k.rule);
  }
  std::printf("\n  fixed vs double: %d winners compared, %d near-ties and %d below resolution excepted, "
              "worst activation error %.2f LSB (bound %d)\n", compared, near_ties, none, worst, kActivationErrorLsb);
  CHECK(worst <= kActivationErrorLsb);
  CHECK(compared > 100000);
  // Each input has at most two non-zero terms, so at most 6 of the 12 rules fire together (the
  // bound behind the worst-case cost in docs/performance.md).
  CHECK(most_firing <= 6);
  CHECK(most_firing >= 4);
}

TEST_GROUP(ChamferDecision){};

TEST(ChamferDecision, LateralForcesAboveTheMomentsMeanChamfered) {
  NormalisedWrench p = neutral();
  p[kFz] = unorm_from_float(0.75f);
  p[kFx] = unorm_from_float(0.63f);   // 0.13 off zero
  p[kMy] = unorm_from_float(0.56f);   // 0.06 off zero
  const ChamferDecision d = decide_chamfer(p);
  CHECK(d.rules == RuleSet::kChamfered);
  CHECK(d.conclusive);
  LONGS_EQUAL(p[kFx] - kUnormHalf, d.lateral_force);
  LONGS_EQUAL(p[kMy] - kUnormHalf, d.lateral_moment);
}

TEST(ChamferDecision, MomentsWithoutLateralForceMeanChamferless) {
  NormalisedWrench p = neutral();
  p[kFz] = unorm_from_float(0.75f);
  p[kFy] = unorm_from_float(0.49f);   // friction noise
  p[kMx] = unorm_from_float(0.44f);
  const ChamferDecision d = decide_chamfer(p);
  CHECK(d.rules == RuleSet::kChamferless);
  CHECK(d.conclusive);
  LONGS_EQUAL(kUnormHalf - p[kMx], d.lateral_moment);
}

TEST(ChamferDecision, TheRatioIsTheBoundary) {
  NormalisedWrench p = neutral();
  p[kMx] = kUnormHalf + 1000;
  p[kFx] = kUnormHalf + 500;  // exactly 0.5 x the moment: chamfered (>=)
  CHECK(decide_chamfer(p).rules == RuleSet::kChamfered);
  p[kFx] = kUnormHalf + 499;
  CHECK(decide_chamfer(p).rules == RuleSet::kChamferless);
}

TEST(ChamferDecision, AFlatCentredContactIsInconclusive) {
  NormalisedWrench p = neutral();
  p[kFz] = kUnormOne;
  p[kFx] = kUnormHalf + 100;
  CHECK_FALSE(decide_chamfer(p).conclusive);
}
