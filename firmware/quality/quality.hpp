// firmware/quality/quality.hpp — seed 004's two-layer fuzzy assembly-quality evaluator (§4.2,
// Fig. 4, Eqs. 11-17): a score in [-1, 0] for every insertion step, 0 the best, -1 the worst.
//
// WHAT IT DOES. Four inputs of one step (StepInputs, docs/compliance.md, "The quality
// evaluator", says why these):
//   fy, fz   the change of the lateral and the axial contact force since the episode's start, N;
//            the evaluator takes their magnitudes, F_Y = |fy|, F_Z = |fz| (Eqs. 11, 12);
//   z        the insertion depth reached, mm from the hole's entry (the seed's Z, Eq. 13);
//   dz       the depth this step gained, mm (the seed's D_Z, read as the step's progress).
// Layer 1: the forces system FLS_A over (F_Y, F_Z) gives `a`, the progress system FLS_B over
// (z, dz) gives `b`; layer 2: the score system FLS_C over (a, b) gives the score. Each system:
// five triangular terms per input (VG, G, M, B, VB; Eq. 15), 25 rules "if x1 is Gi and x2 is Gj
// then out is table[i][j]" (Table 1's grid), AND = min (Eq. 16), and the discrete centroid over
// singleton outputs (Eq. 17): out = sum_k w_k c_k / sum_k w_k over every rule k with w_k > 0,
// c_k the singleton of its consequent. The rules and terms are data (RuleTable), loaded from a
// CRC-checked image (quality_image.hpp); kDefaultRules is the table the board ships with.
//
// DEFINED EDGES (the same as fuzzylite 6's Triangle and a range-locked input variable):
//   - an input beyond its outermost peaks counts as that peak (clamped to [lowest b, highest b]);
//   - membership: 0 outside [a, c], 1 at x == b, (x-a)/(b-a) below b, (c-x)/(c-b) above b;
//   - no rule fired (every w_k == 0, possible only with a table whose terms leave gaps): the
//     system's no_rule_output, and LayerOutput::fired false; layer 2 still runs on it;
//   - an input that is not finite (NaN, inf): nothing is evaluated, Evaluation::scored false and
//     every layer holds its system's no_rule_output.
//
// ARITHMETIC: IEEE-754 single precision (the STM32F405's FPU, -mfloat-abi=hard), every operation
// rounded on its own (-ffp-contract=off for firmware), so the host and the board compute the
// same bits. Why float and not Q15: docs/compliance.md, "Arithmetic".
// ERROR BOUND against exact real arithmetic, for tables whose terms form a Ruspini partition
// (neighbouring triangles meet at each other's peaks, so the memberships of an input sum to 1 and
// at most 4 rules fire, as in the default table): a layer-1 output within 22 u, the score within
// 4 (s 22 u + 3 u) R + 22 u; u = 2^-24 the float rounding unit, s the steepest slope of a
// layer-2 term (1 / its narrowest side), R the range of the score singletons. For kDefaultRules (s = 4, R = 1): 1.3e-6 and 2.3e-5
// (kDefaultScoreErrorBound); tests/firmware/quality checks it against fuzzylite 6 (double).
// COST: evaluate() = 30 memberships (a compare or two each and one division where the input is
// on a ramp), the rules whose two memberships are both > 0 (4 per system in a Ruspini table, 25
// at most) at a min, a multiply and two adds each, three divisions. Under 3,000 QEMU instructions
// on the board image, worst case included: 1,175 on average, 2,288 with all 75 rules firing
// (docs/performance.md, "Quality evaluator"). No heap,
// no recursion, no exceptions; stack under 200 bytes.
// Thread model: a QualityEvaluator is a plain value. evaluate() is const; load() and
// set_table() must not run concurrently with it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill::quality {

// The linguistic values of Eq. 15's fuzzy sets, in the seed's order: very good ... very bad.
enum class Grade : std::uint8_t { kVeryGood = 0, kGood = 1, kMedium = 2, kBad = 3, kVeryBad = 4 };
constexpr int kGradeCount = 5;
constexpr int kRulesPerSystem = kGradeCount * kGradeCount;  // Table 1
constexpr int kSystemCount = 3;                               // FLS_A, FLS_B, FLS_C (Fig. 4)
constexpr int kRuleCount = kSystemCount * kRulesPerSystem;    // 75 instead of 5^4 = 625

// "VG", "G", "M", "B", "VB"; parse_grade returns false (out unchanged) for anything else.
constexpr const char* to_string(Grade g) {
  return g == Grade::kVeryGood ? "VG" : g == Grade::kGood ? "G" : g == Grade::kMedium ? "M" : g == Grade::kBad ? "B" : "VB";
}
bool parse_grade(const char* s, Grade& out);

// The systems, in the image's order.
enum System : std::uint8_t { kForces = 0, kProgress = 1, kScore = 2 };

// Eq. 15: a <= b <= c, a < c.
struct Triangle {
  float a;
  float b;
  float c;
};

// One input's five terms, in Grade order (VG first). Their peaks b are strictly monotone,
// increasing or decreasing (for a force VG is the smallest, for a depth the largest).
struct InputTerms {
  Triangle term[kGradeCount];
};

// Table 1 numbers rule R_n, n = 5 j + i + 1, for the first input's grade i (the row) and the
// second input's grade j (the column); consequent[n - 1] is its output grade.
constexpr int rule_index(int first_grade, int second_grade) { return kGradeCount * second_grade + first_grade; }

struct FuzzySystem {
  InputTerms input[2];
  float output[kGradeCount];  // the singleton of each output grade (Eq. 17's C)
  float no_rule_output;       // the answer when no rule fires
  Grade consequent[kRulesPerSystem];
};

struct RuleTable {
  std::uint32_t revision;  // the table's own number, chosen by whoever edits it (reported, not interpreted)
  FuzzySystem system[kSystemCount];
};

// Why a table is not taken (set_table, decode_image); the previous table is kept on any of them.
enum class TableRefusal : std::uint8_t {
  kNone = 0,
  kTooShort,         // image: fewer bytes than a header
  kBadMagic,         // image: not a quality rules image
  kVersion,          // image: a layout version (or header size) this build does not read
  kSize,             // image: the declared size is not the bytes given, or not the layout's
  kCrc,              // image: the CRC-32 does not check
  kNotFinite,        // a breakpoint, singleton or no-rule output is NaN or infinite
  kBreakpointOrder,  // a term without a <= b <= c and a < c, or peaks not strictly monotone
  kInvalidField,     // a consequent beyond VB, a reserved byte not 0
};

const char* to_string(TableRefusal r);

// Every check of a table, changing nothing. O(75 + 30). `where` (may be null) gets the system
// (0..2) and, for a term, the input (0, 1) and the grade; -1 where it does not apply.
struct RefusalSite {
  int system = -1;
  int input = -1;
  int grade = -1;
};
TableRefusal check_table(const RuleTable& t, RefusalSite* where = nullptr);
// The checks of one system (check_table runs them on all three). `where->system` is left as given.
TableRefusal check_system(const FuzzySystem& s, RefusalSite* where = nullptr);

// One step's inputs (see WHAT IT DOES): forces in N, depths in mm.
struct StepInputs {
  float fy;
  float fz;
  float z;
  float dz;
};

struct LayerOutput {
  float value;
  bool fired;  // at least one rule had w > 0
};

struct Evaluation {
  LayerOutput a;      // FLS_A, the forces
  LayerOutput b;      // FLS_B, the progress
  LayerOutput score;  // FLS_C, the step's quality
  bool scored;        // false: an input was not finite (DEFINED EDGES)
};

// Eq. 15 with the edges above. Contract: none (any finite x). Cost: up to 3 compares, 1 division.
float membership(const Triangle& t, float x);
// The five memberships of x, after clamping it to the terms' peaks. Cost: 5 memberships.
void fuzzify(const InputTerms& terms, float x, float mu[kGradeCount]);
// Every rule's firing strength w_k = min(mu1[i], mu2[j]) in R order (Eq. 16). Cost: 10
// memberships and 25 mins.
void rule_strengths(const FuzzySystem& s, float x1, float x2, float w[kRulesPerSystem]);
// One system: memberships, the rules that fire, the centroid (Eq. 17). Cost: see COST.
LayerOutput infer(const FuzzySystem& s, float x1, float x2);
// The two layers. Cost: see COST.
Evaluation evaluate(const RuleTable& t, const StepInputs& in);

// The table the board ships with (docs/compliance.md, "The quality evaluator", gives every value
// and its reason). Written as Table 1's grid, rows the first input's grade, columns the second's.
namespace default_table {
constexpr Grade VG = Grade::kVeryGood, G = Grade::kGood, M = Grade::kMedium, B = Grade::kBad, VB = Grade::kVeryBad;

// Uniform triangles whose feet are the neighbours' peaks (a Ruspini partition); the outer terms
// have one foot on their own peak. very_good may be above or below very_bad.
constexpr Triangle between(float before, float peak, float after) {
  return before < after ? Triangle{before, peak, after} : Triangle{after, peak, before};
}
constexpr InputTerms uniform(float very_good, float very_bad) {
  // Weighted means, so that round peaks stay round in float (1.6 and 0 give 1.2, 0.8, 0.4).
  const float p[kGradeCount] = {very_good, (3.0f * very_good + very_bad) / 4.0f, (very_good + very_bad) / 2.0f,
                                (very_good + 3.0f * very_bad) / 4.0f, very_bad};
  return InputTerms{{between(p[0], p[0], p[1]), between(p[0], p[1], p[2]), between(p[1], p[2], p[3]),
                     between(p[2], p[3], p[4]), between(p[3], p[4], p[4])}};
}

struct Grid {
  Grade cell[kGradeCount][kGradeCount];  // [first input's grade][second input's grade]
};

constexpr FuzzySystem system_of(const InputTerms& first, const InputTerms& second, const Grid& g) {
  FuzzySystem s{{first, second}, {0.0f, -0.25f, -0.5f, -0.75f, -1.0f}, -1.0f, {}};
  for (int i = 0; i < kGradeCount; ++i) {
    for (int j = 0; j < kGradeCount; ++j) s.consequent[rule_index(i, j)] = g.cell[i][j];
  }
  return s;
}

// FLS_A: the larger force decides; both at least medium (a wedge, or a jam pressed on): one worse.
constexpr Grid kForces{{{VG, G, M, B, VB},    // F_Y VG; columns F_Z VG G M B VB
                        {G, G, M, B, VB},     // F_Y G
                        {M, M, B, VB, VB},    // F_Y M
                        {B, B, VB, VB, VB},   // F_Y B
                        {VB, VB, VB, VB, VB}}};
// FLS_B: the step's progress decides; the deeper the peg, the less a short step costs (it may be
// at the bottom); a shallow peg that does not advance is jammed at the entry.
constexpr Grid kProgress{{{VG, VG, VG, G, G},  // z VG (deep); columns dz VG (full step) ... VB (none)
                          {VG, VG, G, M, M},   // z G
                          {VG, G, M, B, B},    // z M
                          {G, G, M, B, VB},    // z B
                          {G, M, B, VB, VB}}};  // z VB (at the entry)
// FLS_C: never better than the forces (safety first); progress pulls it halfway down:
// max(i, ceil((i + j) / 2)).
constexpr Grid kScore{{{VG, G, G, M, M},     // a VG; columns b VG ... VB
                       {G, G, M, M, B},      // a G
                       {M, M, M, B, B},      // a M
                       {B, B, B, B, VB},     // a B
                       {VB, VB, VB, VB, VB}}};

constexpr InputTerms kForceTerms = uniform(0.0f, 10.0f);   // N: 0 ... the seed's 10 N force stop
constexpr InputTerms kDepthTerms = uniform(30.0f, 0.0f);   // mm: the hole's 30 mm ... the entry
constexpr InputTerms kStepTerms = uniform(1.6f, 0.0f);     // mm: a full 5/3 mm step ... none
constexpr InputTerms kLayerTerms = uniform(0.0f, -1.0f);   // a layer-1 output: 0 ... -1
}  // namespace default_table

constexpr RuleTable kDefaultRules{
    1u,
    {default_table::system_of(default_table::kForceTerms, default_table::kForceTerms, default_table::kForces),
     default_table::system_of(default_table::kDepthTerms, default_table::kStepTerms, default_table::kProgress),
     default_table::system_of(default_table::kLayerTerms, default_table::kLayerTerms, default_table::kScore)}};

constexpr double kDefaultScoreErrorBound = 2.3e-5;  // ERROR BOUND for kDefaultRules

// The evaluator the board runs: a table (kDefaultRules until another is taken) and its use.
class QualityEvaluator {
 public:
  constexpr QualityEvaluator() : table_(kDefaultRules) {}

  // Takes `t` if check_table() passes; otherwise keeps the table it had, counts the refusal and
  // returns why.
  [[nodiscard]] TableRefusal set_table(const RuleTable& t);
  // Decodes a rules image (quality_image.hpp) and takes it: all or nothing, as set_table.
  [[nodiscard]] TableRefusal load(const std::uint8_t* image, std::size_t len);

  Evaluation evaluate(const StepInputs& in) const { return quality::evaluate(table_, in); }
  const RuleTable& table() const { return table_; }
  std::uint32_t refusals() const { return refusals_; }  // tables and images refused since start

 private:
  RuleTable table_;
  std::uint32_t refusals_ = 0;
};

}  // namespace ftskill::quality
