// firmware/fuzzy/fuzzy.hpp — the fuzzy contact-state classifier of seed 000 §4.2.2, in fixed point.
//
// What it does. Six normalised F/T components (fx, fy, fz, mx, my, mz; each a Unorm in [0,1] with
// 0.5 = zero, docs/conventions.md, "Normalised wrench") are fuzzified into three linguistic values each (neg, med, pos) by
// the seed's membership code; each rule's activation is the PRODUCT of its antecedents' memberships
// (the seed's "AND" = product criterion); the rule with the MAXIMUM activation names the motion
// primitive. When every activation is zero the answer is MotionPrimitive::kNone ("no rule fired"),
// never a default motion. Ties go to the rule listed first (the seed's order), so the answer is a
// pure function of the inputs.
//
// Frame. The wrench is the contact wrench ON THE PEG in the tool frame: origin at the centre of the
// peg's tip face (the TCP), z along the peg axis pointing away from the hole (opposite to the
// insertion direction, so a contact pushes +z), x and y the task axes the primitives move along.
// The seed's rule signs hold in this frame (tested against a chamfer contact model in
// tests/firmware/fuzzy); moments about a sensor far above the tip flip the Mx/My signs of a
// chamfer contact, so the F/T pipeline must move the moment reference to the TCP. docs/fuzzy.md.
//
// Membership functions (seed 000 §4.2.2 code, for forces with m_fneg/m_fmed, for moments with
// m_mneg/m_mmed; require 0 <= neg_limit < 0.5 < med_limit <= 1):
//   x <  neg_limit            : neg 1, med 0, pos 0                       (shoulder)
//   neg_limit <= x < 0.5      : neg (0.5-x)/(0.5-neg_limit), med 1-neg, pos 0
//   0.5 <= x <= med_limit     : med (med_limit-x)/(med_limit-0.5), pos 1-med, neg 0
//   x >  med_limit            : pos 1, med 0, neg 0                       (shoulder)
//
// Fixed point. Memberships are Unorms rounded to nearest (one division an input, error <= 0.5
// LSB); an activation is the product of six memberships with a rounding multiply after each
// factor. The error of an activation against the exact real-number value is at most
// kActivationErrorLsb LSB (1 LSB = 1/32768); tests/firmware/fuzzy checks the bound against a
// double-precision reference and against fuzzylite 6. So the fixed-point winner equals the exact
// winner whenever the exact top two activations differ by more than 2 * kActivationErrorLsb LSB.
//
// Cost: classify() = 6 divisions, 12 bit-mask tests (a rule multiplies only when every one of its
// terms can be non-zero; each input has at most two non-zero terms, so at most 6 rules fire) and at
// most 6 x 5 multiplies; no allocation, no recursion, no floating point. Under 900 instructions
// on the QEMU board image, worst case included (docs/performance.md, "Fuzzy classifier").
// Thread model: a Classifier is a plain value; concurrent use of one instance needs no lock as
// long as nobody calls configure() at the same time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "core/normalised_wrench.hpp"
#include "core/unorm.hpp"
#include "platform/status.hpp"

namespace ftskill::fuzzy {

// One normalised wrench, in this order. Values above kUnormOne are a caller bug (contract).
enum Component : std::uint8_t { kFx = 0, kFy = 1, kFz = 2, kMx = 3, kMy = 4, kMz = 5 };
constexpr int kComponentCount = 6;

constexpr int kRuleCount = 12;           // seed 000 §4.2.2: "only 12 were used"
constexpr int kActivationErrorLsb = 6;   // proven bound 5.5 LSB (6 x 0.5 membership + 5 x 0.5 product)

// The linguistic values of one input, and a rule antecedent (kAny: input not considered).
enum class Term : std::uint8_t { kNeg = 0, kMed = 1, kPos = 2, kAny = 3 };

struct Membership {
  Unorm neg;
  Unorm med;
  Unorm pos;
  constexpr Unorm of(Term t) const {
    return t == Term::kNeg ? neg : (t == Term::kMed ? med : (t == Term::kPos ? pos : kUnormOne));
  }
};

// The membership limits: m_fneg, m_fmed for the forces, m_mneg, m_mmed for the moments.
struct Thresholds {
  Unorm force_neg;
  Unorm force_med;
  Unorm moment_neg;
  Unorm moment_med;
};

// Defaults (docs/fuzzy.md explains the choice; the seed chose its own "heuristically").
constexpr Thresholds kDefaultThresholds{unorm_from_float(0.40f), unorm_from_float(0.60f), unorm_from_float(0.45f),
                                        unorm_from_float(0.55f)};

// True when neg < 0.5 < med <= 1 for both pairs (neg >= 0 holds for any Unorm).
constexpr bool thresholds_valid(const Thresholds& t) {
  return t.force_neg < kUnormHalf && t.force_med > kUnormHalf && t.force_med <= kUnormOne &&
         t.moment_neg < kUnormHalf && t.moment_med > kUnormHalf && t.moment_med <= kUnormOne;
}

// The seed's membership code for one input. Contract: neg_limit < 0.5 < med_limit, x <= 1.
// Cost: one division.
Membership fuzzify(Unorm x, Unorm neg_limit, Unorm med_limit);

struct Rule {
  Term antecedent[kComponentCount];  // fx, fy, fz, mx, my, mz
  MotionPrimitive motion;
};

enum class RuleSet : std::uint8_t { kChamfered = 0, kChamferless = 1 };

// "chamfered" / "chamferless"; parse returns false (out unchanged) for anything else.
constexpr const char* to_string(RuleSet r) { return r == RuleSet::kChamfered ? "chamfered" : "chamferless"; }
bool parse_rule_set(const char* s, RuleSet& out);

// The seed's twelve chamfered rules, in the seed's (= MotionPrimitive's) order. The short term
// names live in their own namespace so they do not leak into ftskill::fuzzy.
namespace rule_table {
constexpr Term N = Term::kNeg, M = Term::kMed, P = Term::kPos, A = Term::kAny;
constexpr Rule kChamfered[kRuleCount] = {
    {{P, M, P, M, P, M}, MotionPrimitive::kXPlus},        {{N, M, P, M, N, M}, MotionPrimitive::kXMinus},
    {{M, P, P, N, M, M}, MotionPrimitive::kYPlus},        {{M, N, P, P, M, M}, MotionPrimitive::kYMinus},
    {{M, M, P, M, M, M}, MotionPrimitive::kZPlus},        {{M, M, M, M, M, M}, MotionPrimitive::kZMinus},
    {{M, M, P, M, M, P}, MotionPrimitive::kRzPlus},       {{M, M, P, M, M, N}, MotionPrimitive::kRzMinus},
    {{P, P, P, N, P, M}, MotionPrimitive::kXPlusYPlus},   {{P, N, P, P, P, M}, MotionPrimitive::kXPlusYMinus},
    {{N, P, P, N, N, M}, MotionPrimitive::kXMinusYPlus},  {{N, N, P, P, N, M}, MotionPrimitive::kXMinusYMinus},
};

// Seed 000 §4.2.2: "for chamferless assembly ... the above rules, but without considering force
// in the X and Y axis": the same rules with the Fx and Fy antecedents removed.
constexpr Rule without_lateral_forces(const Rule& r) {
  return Rule{{A, A, r.antecedent[kFz], r.antecedent[kMx], r.antecedent[kMy], r.antecedent[kMz]}, r.motion};
}
constexpr Rule kChamferless[kRuleCount] = {
    without_lateral_forces(kChamfered[0]), without_lateral_forces(kChamfered[1]),  without_lateral_forces(kChamfered[2]),
    without_lateral_forces(kChamfered[3]), without_lateral_forces(kChamfered[4]),  without_lateral_forces(kChamfered[5]),
    without_lateral_forces(kChamfered[6]), without_lateral_forces(kChamfered[7]),  without_lateral_forces(kChamfered[8]),
    without_lateral_forces(kChamfered[9]), without_lateral_forces(kChamfered[10]), without_lateral_forces(kChamfered[11]),
};
}  // namespace rule_table

inline constexpr const Rule (&kChamferedRules)[kRuleCount] = rule_table::kChamfered;
inline constexpr const Rule (&kChamferlessRules)[kRuleCount] = rule_table::kChamferless;

constexpr const Rule* rules_of(RuleSet r) { return r == RuleSet::kChamfered ? kChamferedRules : kChamferlessRules; }

// The answer of one classification. motion == kNone exactly when activation == 0; then rule is -1.
// runner_up is the second-highest activation (a margin below 2 * kActivationErrorLsb means the
// winner is within rounding of a tie).
struct Classification {
  MotionPrimitive motion;
  Unorm activation;
  Unorm runner_up;
  std::int8_t rule;  // index into rules_of(rule set), or -1
};

class Classifier {
 public:
  constexpr Classifier() : thresholds_(kDefaultThresholds) {}

  // Installs new limits. kInvalidArgument (previous limits kept) unless thresholds_valid(t).
  [[nodiscard]] Status configure(const Thresholds& t);
  const Thresholds& thresholds() const { return thresholds_; }

  // The memberships of all six inputs (forces with the force limits, moments with the moment ones).
  // Contract: every component <= kUnormOne. Cost: 6 divisions.
  void fuzzify_all(const NormalisedWrench& p, Membership out[kComponentCount]) const;

  // Every rule's activation, in the rule set's order. Contract as fuzzify_all. Cost as classify().
  void activations(const NormalisedWrench& p, RuleSet rules, Unorm out[kRuleCount]) const;

  // The winning rule (maximum activation; first listed wins a tie) or kNone with activation 0.
  Classification classify(const NormalisedWrench& p, RuleSet rules) const;

 private:
  Thresholds thresholds_;
};

// The chamfer decision at first contact (seed 000 §4.2.2: "the fuzzy algorithm determines the type
// of operation: chamfered or chamferless assembly and chooses the rules to apply depending on the
// magnitude of the moment and force values in the X and Y directions"; chamferless because "these
// forces in comparison with the moments generated around those axes are very small").
//   lateral_force  = max(|fx - 0.5|, |fy - 0.5|),  lateral_moment = max(|mx - 0.5|, |my - 0.5|)
//   chamfered   iff lateral_force >= force_to_moment_ratio * lateral_moment
//   conclusive  iff max(lateral_force, lateral_moment) >= min_deviation (else: a centred or too
//               light contact that tells nothing; rules then holds kChamfered but must not be used)
struct ChamferDecisionConfig {
  Unorm force_to_moment_ratio;  // a ratio in [0,1]
  Unorm min_deviation;          // in normalised units
};
constexpr ChamferDecisionConfig kDefaultChamferDecision{unorm_from_float(0.5f), unorm_from_float(0.02f)};

struct ChamferDecision {
  RuleSet rules;
  bool conclusive;
  Unorm lateral_force;   // the two magnitudes the decision used (reported with it)
  Unorm lateral_moment;
};

// Contract: every component <= kUnormOne. Cost: a few comparisons and one multiply.
ChamferDecision decide_chamfer(const NormalisedWrench& first_contact,
                               const ChamferDecisionConfig& config = kDefaultChamferDecision);

}  // namespace ftskill::fuzzy
