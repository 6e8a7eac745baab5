// Tests of firmware/quality: Eq. 15's membership and its edges, the rules' numbering and firing
// (Eq. 16), the discrete centroid (Eq. 17) and its no-rule answer, the default table's ends, the
// table checks, and the rules image (refusals, round trip, the previous table kept).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "quality/quality.hpp"
#include "quality/quality_image.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::quality;

namespace {

constexpr Triangle kRamp{1.0f, 3.0f, 7.0f};

FuzzySystem& forces(RuleTable& t) { return t.system[kForces]; }

// A table whose force terms leave a gap between G (peak 2.5, feet 0 and 3) and M (feet 4, 7.5):
// a force of 3.5 N belongs to no term.
RuleTable table_with_a_gap() {
  RuleTable t = kDefaultRules;
  forces(t).input[0].term[1] = Triangle{0.0f, 2.5f, 3.0f};
  forces(t).input[0].term[2] = Triangle{4.0f, 5.0f, 7.5f};
  return t;
}

void reseal(std::uint8_t* image) { put_le32(image + kImageBytes - 4, crc32(image, kImageBytes - 4)); }

}  // namespace

TEST_GROUP(Membership){};

TEST(Membership, IsZeroOutsideTheFeet) {
  DOUBLES_EQUAL(0.0, membership(kRamp, 0.5f), 0.0);
  DOUBLES_EQUAL(0.0, membership(kRamp, 1.0f), 0.0);
  DOUBLES_EQUAL(0.0, membership(kRamp, 7.0f), 0.0);
  DOUBLES_EQUAL(0.0, membership(kRamp, 9.0f), 0.0);
}

TEST(Membership, IsOneAtThePeak) { DOUBLES_EQUAL(1.0, membership(kRamp, 3.0f), 0.0); }

TEST(Membership, RisesAndFallsLinearlyAsEquation15) {
  DOUBLES_EQUAL(0.5, membership(kRamp, 2.0f), 1e-7);  // (x - a) / (b - a)
  DOUBLES_EQUAL(0.75, membership(kRamp, 4.0f), 1e-7);  // (c - x) / (c - b)
}

TEST(Membership, AShoulderWithItsFootOnThePeakIsOneThere) {
  DOUBLES_EQUAL(1.0, membership(Triangle{0.0f, 0.0f, 2.5f}, 0.0f), 0.0);
  DOUBLES_EQUAL(1.0, membership(Triangle{7.5f, 10.0f, 10.0f}, 10.0f), 0.0);
}

TEST_GROUP(Fuzzify){};

TEST(Fuzzify, AnInputBeyondTheOutermostPeakCountsAsThatPeak) {
  float mu[kGradeCount];
  fuzzify(default_table::kForceTerms, 25.0f, mu);  // 25 N: fully very bad
  DOUBLES_EQUAL(1.0, mu[4], 0.0);
  DOUBLES_EQUAL(0.0, mu[3], 0.0);
  fuzzify(default_table::kDepthTerms, -3.0f, mu);  // above the entry: fully very bad (VB is at 0 mm)
  DOUBLES_EQUAL(1.0, mu[4], 0.0);
  fuzzify(default_table::kDepthTerms, 31.0f, mu);  // past the 30 mm hole: fully very good
  DOUBLES_EQUAL(1.0, mu[0], 0.0);
}

TEST(Fuzzify, TheDefaultTermsOfAnInputSumToOne) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.1f, 1.1f);  // over the peaks' range and 10 % beyond each end
  for (const InputTerms* terms : {&default_table::kForceTerms, &default_table::kDepthTerms, &default_table::kStepTerms,
                                  &default_table::kLayerTerms}) {
    const float first = terms->term[0].b, last = terms->term[kGradeCount - 1].b;
    for (int n = 0; n < 1000; ++n) {
      float mu[kGradeCount];
      fuzzify(*terms, first + (last - first) * u(rng), mu);
      DOUBLES_EQUAL(1.0, mu[0] + mu[1] + mu[2] + mu[3] + mu[4], 1e-6);
    }
  }
}

TEST_GROUP(Rules){};

TEST(Rules, AreNumberedAsTable1ColumnByColumn) {
  LONGS_EQUAL(0, rule_index(0, 0));   // R1: first VG, second VG
  LONGS_EQUAL(1, rule_index(1, 0));   // R2: first G, second VG
  LONGS_EQUAL(5, rule_index(0, 1));   // R6: first VG, second G
  LONGS_EQUAL(24, rule_index(4, 4));  // R25
}

TEST(Rules, FireWithTheMinimumOfTheirTwoMemberships) {
  // F_Y = 1 N: VG 0.6, G 0.4; F_Z = 6 N: M 0.6, B 0.4.
  float w[kRulesPerSystem];
  rule_strengths(kDefaultRules.system[kForces], 1.0f, 6.0f, w);
  DOUBLES_EQUAL(0.6, w[rule_index(0, 2)], 1e-6);  // VG and M
  DOUBLES_EQUAL(0.4, w[rule_index(0, 3)], 1e-6);  // VG and B
  DOUBLES_EQUAL(0.4, w[rule_index(1, 2)], 1e-6);  // G and M
  DOUBLES_EQUAL(0.4, w[rule_index(1, 3)], 1e-6);  // G and B
  int fired = 0;
  for (float x : w) fired += x > 0.0f ? 1 : 0;
  LONGS_EQUAL(4, fired);
}

TEST(Rules, TheForceSignDoesNotMatterOnlyItsMagnitude) {
  const Evaluation plus = evaluate(kDefaultRules, StepInputs{3.0f, 4.0f, 10.0f, 1.0f});
  const Evaluation minus = evaluate(kDefaultRules, StepInputs{-3.0f, -4.0f, 10.0f, 1.0f});
  DOUBLES_EQUAL(plus.score.value, minus.score.value, 0.0);
}

TEST_GROUP(Centroid){};

TEST(Centroid, IsTheWeightedMeanOfTheFiredRulesSingletons) {
  // F_Y = 1, F_Z = 6 (above): VG&M -> M (-0.5) at 0.6, VG&B -> B (-0.75), G&M -> M, G&B -> B at 0.4.
  const LayerOutput a = infer(kDefaultRules.system[kForces], 1.0f, 6.0f);
  CHECK(a.fired);
  const double expected = (0.6 * -0.5 + 0.4 * -0.75 + 0.4 * -0.5 + 0.4 * -0.75) / (0.6 + 0.4 + 0.4 + 0.4);
  DOUBLES_EQUAL(expected, a.value, 1e-6);
}

TEST(Centroid, OneRuleAtFullStrengthGivesItsSingleton) {
  const LayerOutput a = infer(kDefaultRules.system[kForces], 5.0f, 0.0f);  // M and VG -> M
  DOUBLES_EQUAL(-0.5, a.value, 0.0);
}

TEST(Centroid, NoRuleFiredGivesTheNoRuleOutputAndSaysSo) {
  RuleTable t = table_with_a_gap();
  forces(t).no_rule_output = -0.9f;
  const LayerOutput a = infer(forces(t), 3.5f, 0.0f);
  CHECK_FALSE(a.fired);
  DOUBLES_EQUAL(-0.9, a.value, 1e-7);
  const Evaluation e = evaluate(t, StepInputs{3.5f, 0.0f, 30.0f, 1.6f});
  CHECK_FALSE(e.a.fired);
  CHECK(e.b.fired);
  CHECK(e.score.fired);  // layer 2 runs on the no-rule output
  CHECK(e.scored);
}

TEST(Centroid, ANonFiniteInputIsNotScored) {
  const Evaluation e = evaluate(kDefaultRules, StepInputs{NAN, 0.0f, 10.0f, 1.0f});
  CHECK_FALSE(e.scored);
  CHECK_FALSE(e.score.fired);
  DOUBLES_EQUAL(-1.0, e.score.value, 0.0);
  CHECK_FALSE(evaluate(kDefaultRules, StepInputs{0.0f, 0.0f, INFINITY, 1.0f}).scored);
}

TEST_GROUP(DefaultTable){};

TEST(DefaultTable, PassesItsOwnChecks) { LONGS_EQUAL(static_cast<int>(TableRefusal::kNone), static_cast<int>(check_table(kDefaultRules))); }

TEST(DefaultTable, SmallForcesAndAFullStepDeepInScoreZero) {
  const Evaluation e = evaluate(kDefaultRules, StepInputs{0.0f, 0.0f, 30.0f, 1.6f});
  DOUBLES_EQUAL(0.0, e.a.value, 0.0);
  DOUBLES_EQUAL(0.0, e.b.value, 0.0);
  DOUBLES_EQUAL(0.0, e.score.value, 0.0);
}

TEST(DefaultTable, ForcesAtTheStopAndNoProgressAtTheEntryScoreMinusOne) {
  const Evaluation e = evaluate(kDefaultRules, StepInputs{10.0f, 10.0f, 0.0f, 0.0f});
  DOUBLES_EQUAL(-1.0, e.score.value, 0.0);
}

TEST(DefaultTable, AForceAtTheStopIsVeryBadHoweverGoodTheProgress) {
  DOUBLES_EQUAL(-1.0, evaluate(kDefaultRules, StepInputs{10.0f, 0.0f, 30.0f, 1.6f}).score.value, 0.0);
}

TEST(DefaultTable, MoreForceNeverScoresBetter) {
  for (float z : {0.0f, 12.0f, 30.0f}) {
    float previous = 1.0f;
    for (float f = 0.0f; f <= 12.0f; f += 0.25f) {
      const float s = evaluate(kDefaultRules, StepInputs{f, 0.5f * f, z, 1.0f}).score.value;
      CHECK(s <= previous + 1e-6f);
      CHECK(s >= -1.0f && s <= 0.0f);
      previous = s;
    }
  }
}

TEST(DefaultTable, MoreProgressNeverScoresWorse) {
  for (float z : {0.0f, 7.5f, 20.0f, 30.0f}) {
    float previous = -2.0f;
    for (float dz = -0.5f; dz <= 2.0f; dz += 0.05f) {
      const float s = evaluate(kDefaultRules, StepInputs{1.0f, 1.0f, z, dz}).score.value;
      CHECK(s >= previous - 1e-6f);
      previous = s;
    }
  }
}

TEST_GROUP(TableChecks){};

TEST(TableChecks, RefusesATermWithItsPeakOutsideItsFeet) {
  RuleTable t = kDefaultRules;
  forces(t).input[1].term[2] = Triangle{2.5f, 8.0f, 7.5f};
  RefusalSite site;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kBreakpointOrder), static_cast<int>(check_table(t, &site)));
  LONGS_EQUAL(0, site.system);
  LONGS_EQUAL(1, site.input);
  LONGS_EQUAL(2, site.grade);
}

TEST(TableChecks, RefusesPeaksThatAreNotMonotone) {
  RuleTable t = kDefaultRules;
  t.system[kProgress].input[0].term[3] = Triangle{14.0f, 16.0f, 18.0f};  // B above M on the depth
  RefusalSite site;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kBreakpointOrder), static_cast<int>(check_table(t, &site)));
  LONGS_EQUAL(1, site.system);
  LONGS_EQUAL(3, site.grade);
}

TEST(TableChecks, RefusesADegenerateTerm) {
  RuleTable t = kDefaultRules;
  forces(t).input[0].term[2] = Triangle{5.0f, 5.0f, 5.0f};
  LONGS_EQUAL(static_cast<int>(TableRefusal::kBreakpointOrder), static_cast<int>(check_table(t)));
}

TEST(TableChecks, RefusesANumberThatIsNotFinite) {
  RuleTable t = kDefaultRules;
  t.system[kScore].output[2] = NAN;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kNotFinite), static_cast<int>(check_table(t)));
  t = kDefaultRules;
  forces(t).input[0].term[4].c = INFINITY;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kNotFinite), static_cast<int>(check_table(t)));
}

TEST(TableChecks, RefusesAConsequentBeyondVeryBad) {
  RuleTable t = kDefaultRules;
  t.system[kScore].consequent[7] = static_cast<Grade>(5);
  RefusalSite site;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kInvalidField), static_cast<int>(check_table(t, &site)));
  LONGS_EQUAL(2, site.system);
  LONGS_EQUAL(7, site.grade);
}

TEST(TableChecks, TheEvaluatorKeepsItsTableWhenOneIsRefused) {
  QualityEvaluator q;
  RuleTable t = kDefaultRules;
  t.revision = 9;
  forces(t).input[0].term[0] = Triangle{1.0f, 0.0f, 2.5f};
  LONGS_EQUAL(static_cast<int>(TableRefusal::kBreakpointOrder), static_cast<int>(q.set_table(t)));
  LONGS_EQUAL(1, q.table().revision);
  LONGS_EQUAL(1, q.refusals());
  t = kDefaultRules;
  t.revision = 9;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kNone), static_cast<int>(q.set_table(t)));
  LONGS_EQUAL(9, q.table().revision);
}

TEST(Rules, GradeNamesReadBack) {
  for (int g = 0; g < kGradeCount; ++g) {
    Grade out = Grade::kMedium;
    CHECK(parse_grade(to_string(static_cast<Grade>(g)), out));
    LONGS_EQUAL(g, static_cast<int>(out));
  }
  Grade out = Grade::kMedium;
  CHECK_FALSE(parse_grade("V", out));
  CHECK_FALSE(parse_grade("VGG", out));
  CHECK_FALSE(parse_grade("vg", out));
  LONGS_EQUAL(static_cast<int>(Grade::kMedium), static_cast<int>(out));
}

TEST_GROUP(RulesImage) {
  std::uint8_t image[kImageBytes + 8] = {};
  std::size_t written = 0;
  RuleTable edited = kDefaultRules;
  void setup() override {
    edited.revision = 42;
    edited.system[kScore].consequent[rule_index(0, 4)] = Grade::kBad;
    edited.system[kForces].input[0].term[4] = Triangle{7.5f, 12.0f, 12.0f};
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(encode_image(edited, image, sizeof image, written)));
  }
  TableRefusal load_into(QualityEvaluator& q, std::size_t len) { return q.load(image, len); }
};

TEST(RulesImage, RoundTripsEveryField) {
  LONGS_EQUAL(kImageBytes, written);
  RuleTable back{};
  LONGS_EQUAL(static_cast<int>(TableRefusal::kNone), static_cast<int>(decode_image(image, written, back)));
  MEMCMP_EQUAL(&edited, &back, sizeof back);
}

TEST(RulesImage, StartsWithItsMagicAndEndsWithItsCrc) {
  BYTES_EQUAL('Q', image[0]);
  BYTES_EQUAL('R', image[1]);
  BYTES_EQUAL('U', image[2]);
  BYTES_EQUAL('L', image[3]);
  LONGS_EQUAL(kImageBytes, get_le32(image + 8));
  LONGS_EQUAL(42, get_le32(image + 12));
  LONGS_EQUAL(crc32(image, kImageBytes - 4), get_le32(image + kImageBytes - 4));
}

TEST(RulesImage, LoadTakesTheTable) {
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kNone), static_cast<int>(load_into(q, written)));
  LONGS_EQUAL(42, q.table().revision);
  LONGS_EQUAL(0, q.refusals());
}

TEST(RulesImage, RefusesBadMagicAndKeepsThePreviousTable) {
  image[0] = 'X';
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kBadMagic), static_cast<int>(load_into(q, written)));
  LONGS_EQUAL(1, q.table().revision);
  LONGS_EQUAL(1, q.refusals());
}

TEST(RulesImage, RefusesAnotherVersion) {
  put_le16(image + 4, 2);
  reseal(image);
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kVersion), static_cast<int>(load_into(q, written)));
}

TEST(RulesImage, RefusesAnotherHeaderSize) {
  put_le16(image + 6, 20);
  reseal(image);
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kVersion), static_cast<int>(load_into(q, written)));
}

TEST(RulesImage, RefusesALengthThatIsNotTheDeclaredOne) {
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kSize), static_cast<int>(load_into(q, written - 1)));
  LONGS_EQUAL(static_cast<int>(TableRefusal::kSize), static_cast<int>(load_into(q, written + 4)));
  put_le32(image + 8, kImageBytes + 4);
  LONGS_EQUAL(static_cast<int>(TableRefusal::kSize), static_cast<int>(load_into(q, written + 4)));
  LONGS_EQUAL(static_cast<int>(TableRefusal::kTooShort), static_cast<int>(load_into(q, 15)));
  LONGS_EQUAL(1, q.table().revision);
}

TEST(RulesImage, RefusesABitFlipAnywhereByItsCrc) {
  QualityEvaluator q;
  for (std::size_t at = 16; at < kImageBytes; at += 37) {
    image[at] ^= 0x10u;
    LONGS_EQUAL(static_cast<int>(TableRefusal::kCrc), static_cast<int>(load_into(q, written)));
    image[at] ^= 0x10u;
  }
  LONGS_EQUAL(1, q.table().revision);
}

TEST(RulesImage, RefusesOutOfOrderBreakpointsUnderAGoodCrc) {
  // FLS_B's first input (the depth), term M: b (offset 4 of its 12 bytes) above c.
  std::uint8_t* term = image + kImageHeaderBytes + kSystemBytes * 1 + 12 * 2;
  put_le32(term + 4, float_bits(40.0f));
  reseal(image);
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kBreakpointOrder), static_cast<int>(load_into(q, written)));
  LONGS_EQUAL(1, q.table().revision);
}

TEST(RulesImage, RefusesAConsequentBeyondVeryBadUnderAGoodCrc) {
  image[kImageHeaderBytes + 144 + 3] = 7;
  reseal(image);
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kInvalidField), static_cast<int>(load_into(q, written)));
}

TEST(RulesImage, RefusesAReservedByteThatIsNotZero) {
  image[kImageHeaderBytes + 2 * kSystemBytes + 170] = 1;
  reseal(image);
  QualityEvaluator q;
  LONGS_EQUAL(static_cast<int>(TableRefusal::kInvalidField), static_cast<int>(load_into(q, written)));
}

TEST(RulesImage, EncodeRefusesASmallBufferOrABadTableWithoutWriting) {
  std::uint8_t small[kImageBytes - 1] = {};
  std::size_t n = 0;
  LONGS_EQUAL(static_cast<int>(Status::kFull), static_cast<int>(encode_image(kDefaultRules, small, sizeof small, n)));
  RuleTable bad = kDefaultRules;
  bad.system[kForces].output[0] = NAN;
  std::uint8_t out[kImageBytes] = {};
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(encode_image(bad, out, sizeof out, n)));
  LONGS_EQUAL(0, n);
  for (std::uint8_t b : out) LONGS_EQUAL(0, b);
}
