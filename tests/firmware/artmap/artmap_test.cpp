// Behaviour of the bounded Fuzzy ARTMAP: learning, match tracking, capacity, persistence, and
// agreement with the floating-point reference (artmap_reference.hpp) on random data.
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "artmap/artmap.hpp"
#include "artmap_reference.hpp"
#include "core/motion.hpp"
#include "test_data.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::artmap;

namespace {

using Net6 = FuzzyArtmap<6, 256, 16>;

void pattern_of(const float (&x)[6], Unorm (&out)[6]) {
  for (int i = 0; i < 6; ++i) out[i] = unorm_from_float(x[i]);
}

}  // namespace

TEST_GROUP(FuzzyArtmap) {
  std::unique_ptr<Net6> net{new Net6()};
};

TEST(FuzzyArtmap, DefaultsAreTheSeedSettings) {
  const Config c = net->config();
  CHECK_EQUAL(unorm_from_float(0.2f), c.rho_a);
  CHECK_EQUAL(unorm_from_float(0.9f), c.rho_b);
  CHECK_EQUAL(unorm_from_float(0.9f), c.rho_map);
  CHECK_EQUAL(kUnormOne, c.beta);
  CHECK_EQUAL(2, c.epochs);
  CHECK_EQUAL(6, Net6::kInputs);
  CHECK_EQUAL(6, Net6::kTargets);
}

TEST(FuzzyArtmap, EmptyNetworkPredictsNothing) {
  Unorm p[6] = {1, 2, 3, 4, 5, 6};
  CHECK_FALSE(net->predict(p).found());
  Unorm out[6];
  CHECK_EQUAL(static_cast<int>(Status::kEmpty), static_cast<int>(net->predict_target(p, out)));
}

TEST(FuzzyArtmap, LearnedPairIsRecalledWithItsMotionVector) {
  Unorm p[6];
  pattern_of({0.5f, 0.7f, 0.3f, 0.5f, 0.5f, 0.6f}, p);
  Unorm motion[6];
  motion_vector(MotionPrimitive::kXMinus, motion);
  CHECK_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(net->learn(p, motion)));
  CHECK_EQUAL(1, net->categories_a());
  CHECK_EQUAL(1, net->categories_b());
  Unorm out[6] = {};
  CHECK_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(net->predict_target(p, out)));
  MEMCMP_EQUAL(motion, out, sizeof out);
  // The ARTa weights are the complement-coded pattern (fast commit).
  for (int i = 0; i < 6; ++i) {
    CHECK_EQUAL(p[i], net->weights_a(0)[i]);
    CHECK_EQUAL(kUnormOne - p[i], net->weights_a(0)[6 + i]);
  }
}

TEST(FuzzyArtmap, UnfamiliarPatternIsPredictedButFlagged) {
  Config c;
  c.rho_a = unorm_from_float(0.9f);
  CHECK_TRUE(ok(net->configure(c)));
  Unorm p[6] = {0, 0, 0, 0, 0, 0};
  Unorm q[6] = {32768, 32768, 32768, 0, 0, 0};
  CHECK_TRUE(ok(net->learn_class(p, 3)));
  const Prediction near = net->predict(p);
  CHECK_TRUE(near.familiar);
  CHECK_EQUAL(6u * kUnormOne, near.match);
  const Prediction far = net->predict(q);
  CHECK_TRUE(far.found());
  CHECK_EQUAL(3, far.category_b);
  CHECK_FALSE(far.familiar);  // match 3/6 < 0.9
  Unorm out[6];
  CHECK_EQUAL(static_cast<int>(Status::kEmpty), static_cast<int>(net->predict_target(q, out)));
}

TEST(FuzzyArtmap, SamePairTwiceDoesNotGrowTheNetwork) {
  Unorm p[6];
  pattern_of({0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f}, p);
  Unorm m[6];
  motion_vector(MotionPrimitive::kYPlus, m);
  CHECK_TRUE(ok(net->learn(p, m)));
  CHECK_TRUE(ok(net->learn(p, m)));
  CHECK_EQUAL(1, net->categories_a());
  CHECK_EQUAL(2u, net->diagnostics().learned);
}

TEST(FuzzyArtmap, FastLearningShrinksTheCategoryToTheFuzzyAnd) {
  Unorm a[6], b[6];
  pattern_of({0.50f, 0.50f, 0.50f, 0.50f, 0.50f, 0.50f}, a);
  pattern_of({0.55f, 0.45f, 0.50f, 0.50f, 0.50f, 0.50f}, b);
  CHECK_TRUE(ok(net->learn_class(a, 0)));
  CHECK_TRUE(ok(net->learn_class(b, 0)));
  CHECK_EQUAL(1, net->categories_a());
  const Unorm* w = net->weights_a(0);
  CHECK_EQUAL(a[0], w[0]);                 // lower corner: min
  CHECK_EQUAL(b[1], w[1]);
  CHECK_EQUAL(kUnormOne - b[0], w[6]);     // complement part: min of complements = 1 - max
  CHECK_EQUAL(kUnormOne - a[1], w[7]);
}

TEST(FuzzyArtmap, SlowLearningMovesWeightsPartOfTheWay) {
  Config c;
  c.beta = kUnormHalf;
  CHECK_TRUE(ok(net->configure(c)));
  Unorm a[6], b[6];
  pattern_of({0.50f, 0.50f, 0.50f, 0.50f, 0.50f, 0.50f}, a);
  pattern_of({0.30f, 0.50f, 0.50f, 0.50f, 0.50f, 0.50f}, b);
  CHECK_TRUE(ok(net->learn_class(a, 0)));
  CHECK_TRUE(ok(net->learn_class(b, 0)));
  CHECK_EQUAL(1, net->categories_a());
  // w0 := 0.5 min(0.3, 0.5) + 0.5 x 0.5 = 0.4
  CHECK_EQUAL(unorm_from_float(0.4f), net->weights_a(0)[0]);
  CHECK_EQUAL(kUnormHalf, net->weights_a(0)[6]);  // min(0.7, 0.5) = 0.5: unchanged
}

TEST(FuzzyArtmap, MatchTrackingSplitsNearbyPatternsWithDifferentTargets) {
  Unorm a[6], b[6];
  pattern_of({0.50f, 0.50f, 0.50f, 0.50f, 0.50f, 0.50f}, a);
  pattern_of({0.52f, 0.50f, 0.50f, 0.50f, 0.50f, 0.50f}, b);
  CHECK_TRUE(ok(net->learn_class(a, 0)));
  CHECK_TRUE(ok(net->learn_class(b, 1)));
  CHECK_EQUAL(2, net->categories_a());
  CHECK_EQUAL(1u, net->diagnostics().match_tracking_steps);
  CHECK_EQUAL(0, net->predict(a).category_b);
  CHECK_EQUAL(1, net->predict(b).category_b);
}

TEST(FuzzyArtmap, ContradictoryCopyOfAPatternIsRefusedAndCounted) {
  Unorm a[6];
  pattern_of({0.2f, 0.4f, 0.6f, 0.8f, 0.5f, 0.5f}, a);
  CHECK_TRUE(ok(net->learn_class(a, 0)));
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(net->learn_class(a, 1)));
  CHECK_EQUAL(1, net->categories_a());
  CHECK_EQUAL(1u, net->diagnostics().conflicts);
  CHECK_EQUAL(0, net->predict(a).category_b);
}

TEST(FuzzyArtmap, FullArtaRefusesWithoutChangingAnything) {
  FuzzyArtmap<6, 2, 4> small;
  Unorm p[3][6];
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 6; ++i) p[k][i] = static_cast<Unorm>(1000 + 9000 * k + 100 * i);
  }
  CHECK_TRUE(ok(small.learn_class(p[0], 0)));
  CHECK_TRUE(ok(small.learn_class(p[1], 1)));
  Unorm before[2][12];
  std::memcpy(before[0], small.weights_a(0), sizeof before[0]);
  std::memcpy(before[1], small.weights_a(1), sizeof before[1]);
  CHECK_EQUAL(static_cast<int>(Status::kFull), static_cast<int>(small.learn_class(p[2], 2)));
  const Diagnostics d = small.diagnostics();
  CHECK_EQUAL(2, d.capacity_a);
  CHECK_EQUAL(2, d.used_a);
  CHECK_EQUAL(2, d.peak_a);
  CHECK_EQUAL(1u, d.refused);
  CHECK_EQUAL(2, d.used_b);  // the refused pair's class was not committed either
  MEMCMP_EQUAL(before[0], small.weights_a(0), sizeof before[0]);
  MEMCMP_EQUAL(before[1], small.weights_a(1), sizeof before[1]);
  CHECK_EQUAL(0, small.predict(p[0]).category_b);
  CHECK_EQUAL(1, small.predict(p[1]).category_b);
}

TEST(FuzzyArtmap, FullArtbRefusesWithoutCommittingInArta) {
  FuzzyArtmap<6, 8, 2> small;
  Unorm p[6] = {100, 200, 300, 400, 500, 600};
  Unorm m[6];
  motion_vector(MotionPrimitive::kXPlus, m);
  CHECK_TRUE(ok(small.learn(p, m)));
  motion_vector(MotionPrimitive::kZMinus, m);
  p[0] = 30000;
  CHECK_TRUE(ok(small.learn(p, m)));
  motion_vector(MotionPrimitive::kRzPlus, m);
  p[1] = 30000;
  CHECK_EQUAL(static_cast<int>(Status::kFull), static_cast<int>(small.learn(p, m)));
  CHECK_EQUAL(2, small.categories_a());
  CHECK_EQUAL(2, small.categories_b());
  CHECK_EQUAL(1u, small.diagnostics().refused);
}

TEST(FuzzyArtmap, RunTimeLimitCapsBelowTheCompileTimeCapacity) {
  Config c;
  c.limit_a = 1;
  CHECK_TRUE(ok(net->configure(c)));
  Unorm a[6] = {0, 0, 0, 0, 0, 0};
  Unorm b[6] = {32768, 32768, 32768, 32768, 32768, 32768};
  CHECK_TRUE(ok(net->learn_class(a, 0)));
  CHECK_EQUAL(static_cast<int>(Status::kFull), static_cast<int>(net->learn_class(b, 1)));
  CHECK_EQUAL(1, net->diagnostics().capacity_a);
}

TEST(FuzzyArtmap, RejectsComponentsAboveOneAndBadClasses) {
  Unorm bad[6] = {0, 0, 40000, 0, 0, 0};
  Unorm m[6];
  motion_vector(MotionPrimitive::kXPlus, m);
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->learn(bad, m)));
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->learn(m, bad)));
  Unorm good[6] = {};
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->learn_class(good, 16)));
  CHECK_FALSE(net->predict(bad).found());
  CHECK_EQUAL(0, net->categories_a());
  CHECK_EQUAL(4u, net->diagnostics().invalid);
}

TEST(FuzzyArtmap, ConfigureRejectsValuesOutOfRangeAndKeepsTheOldOnes) {
  Config c;
  c.rho_map = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->configure(c)));
  c = Config{};
  c.alpha = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->configure(c)));
  c = Config{};
  c.beta = 40000;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->configure(c)));
  c = Config{};
  c.epochs = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->configure(c)));
  c = Config{};
  c.limit_a = 257;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(net->configure(c)));
  CHECK_EQUAL(2, net->config().epochs);
}

TEST(FuzzyArtmap, TrainRunsTheConfiguredEpochs) {
  Net6::Pair pairs[3];
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 6; ++i) pairs[k].pattern[i] = static_cast<Unorm>(3000 * (k + 1) + 1000 * i);
    motion_vector(static_cast<MotionPrimitive>(k * 2), pairs[k].target);
  }
  CHECK_TRUE(ok(net->train(pairs, 3)));
  CHECK_EQUAL(6u, net->diagnostics().learned);  // 2 epochs x 3 pairs
  for (int k = 0; k < 3; ++k) {
    Unorm out[6];
    CHECK_TRUE(ok(net->predict_target(pairs[k].pattern, out)));
    MEMCMP_EQUAL(pairs[k].target, out, sizeof out);
  }
}

// A finding about the seed's settings, kept as a test so nobody is surprised: with the motion
// encoding of docs/conventions.md, "ARTb motion vector" (0, 0.5, 1), X+ and X+Y+ differ by 0.5 in one of 12 complement-coded
// components, match 11/12 = 0.917 >= rho_b 0.9, and share one ARTb category. rho_b above 11/12
// keeps all twelve primitives apart.
TEST(FuzzyArtmap, SeedRhoBMergesPrimitivesThatDifferByHalfInOneAxis) {
  Unorm p1[6] = {1000, 1000, 1000, 1000, 1000, 1000};
  Unorm p2[6] = {30000, 30000, 30000, 30000, 30000, 30000};
  Unorm m1[6], m2[6];
  motion_vector(MotionPrimitive::kXPlus, m1);
  motion_vector(MotionPrimitive::kXPlusYPlus, m2);
  CHECK_TRUE(ok(net->learn(p1, m1)));
  CHECK_TRUE(ok(net->learn(p2, m2)));
  CHECK_EQUAL(1, net->categories_b());

  Net6 strict;
  Config c;
  c.rho_b = unorm_from_float(0.95f);
  CHECK_TRUE(ok(strict.configure(c)));
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    Unorm p[6];
    for (int i = 0; i < 6; ++i) p[i] = static_cast<Unorm>(2500 * k + 100 * i);
    Unorm m[6];
    motion_vector(static_cast<MotionPrimitive>(k), m);
    CHECK_TRUE(ok(strict.learn(p, m)));
  }
  CHECK_EQUAL(kMotionPrimitiveCount, strict.categories_b());
}

TEST(FuzzyArtmap, ExportImportRoundTripPredictsTheSame) {
  test::Lcg rng(7);
  struct P {
    Unorm v[6];
  };
  std::vector<P> pats(200);
  for (auto& p : pats) {
    for (auto& x : p.v) x = static_cast<Unorm>(rng.below(kUnormOne + 1));
    Unorm m[6];
    motion_vector(static_cast<MotionPrimitive>(rng.below(12)), m);
    (void)net->learn(p.v, m);
  }
  std::vector<std::uint8_t> bytes(net->serialized_size());
  SpanSink sink(bytes.data(), bytes.size());
  CHECK_TRUE(ok(net->export_weights(sink)));
  CHECK_EQUAL(bytes.size(), sink.used());
  std::unique_ptr<Net6> copy(new Net6());
  SpanSource src(bytes.data(), bytes.size());
  CHECK_TRUE(ok(copy->import_weights(src)));
  CHECK_EQUAL(net->categories_a(), copy->categories_a());
  CHECK_EQUAL(net->categories_b(), copy->categories_b());
  for (auto& p : pats) {
    const auto& a = p.v;
    CHECK_EQUAL(net->predict(a).category_a, copy->predict(a).category_a);
    CHECK_EQUAL(net->predict(a).category_b, copy->predict(a).category_b);
  }
}

TEST(FuzzyArtmap, ImportRejectsBadExportsAndLeavesTheNetworkEmpty) {
  Unorm p[6] = {100, 200, 300, 400, 500, 600};
  Unorm m[6];
  motion_vector(MotionPrimitive::kXPlus, m);
  CHECK_TRUE(ok(net->learn(p, m)));
  std::vector<std::uint8_t> good(net->serialized_size());
  SpanSink sink(good.data(), good.size());
  CHECK_TRUE(ok(net->export_weights(sink)));

  auto rejects = [&](std::vector<std::uint8_t> bytes) {
    std::unique_ptr<Net6> target(new Net6());
    CHECK_TRUE(ok(target->learn(p, m)));
    SpanSource src(bytes.data(), bytes.size());
    CHECK_EQUAL(static_cast<int>(Status::kCorrupt), static_cast<int>(target->import_weights(src)));
    CHECK_EQUAL(0, target->categories_a());
  };
  std::vector<std::uint8_t> b = good;
  b[2] = 5;  // M
  rejects(b);
  b = good;
  b[10 + 24] = 1;  // label 1 >= used_b
  rejects(b);
  b = good;
  b[10] = 0xFF;  // weight > 1
  b[11] = 0xFF;
  rejects(b);
  b = good;
  b.resize(b.size() - 1);  // truncated
  rejects(b);
  // A network of other dimensions refuses the export.
  FuzzyArtmap<5, 8, 4> other;
  SpanSource src(good.data(), good.size());
  CHECK_EQUAL(static_cast<int>(Status::kCorrupt), static_cast<int>(other.import_weights(src)));
}

// Integer network against the double reference on random data: the same categories, labels,
// weights and predictions, for fast and slow learning and several vigilances.
TEST(FuzzyArtmap, AgreesWithTheFloatReferenceOnRandomData) {
  struct Case {
    float rho_a, rho_b, beta;
  } cases[] = {{0.2f, 0.9f, 1.0f}, {0.0f, 0.9f, 1.0f}, {0.75f, 0.8f, 1.0f}, {0.5f, 0.9f, 0.25f}, {0.2f, 0.9f, 0.5f}};
  for (const Case& cs : cases) {
    std::unique_ptr<Net6> fw(new Net6());
    Config c;
    c.rho_a = unorm_from_float(cs.rho_a);
    c.rho_b = unorm_from_float(cs.rho_b);
    c.beta = unorm_from_float(cs.beta);
    CHECK_TRUE(ok(fw->configure(c)));
    test::ReferenceSettings rs;
    rs.rho_a = c.rho_a / 32768.0;
    rs.rho_b = c.rho_b / 32768.0;
    rs.alpha = c.alpha / 32768.0;
    rs.beta = c.beta / 32768.0;
    test::FuzzyArtmapReference ref(6, 6, rs);
    test::Lcg rng(static_cast<std::uint32_t>(cs.rho_a * 100 + cs.beta * 10));
    for (int n = 0; n < 400; ++n) {
      Unorm p[6], m[6];
      // Clustered patterns: a few centres with noise, so categories get reused and refined.
      const int centre = static_cast<int>(rng.below(5));
      for (int i = 0; i < 6; ++i) {
        const int v = 5000 + 5000 * centre + static_cast<int>(rng.below(6000)) - 3000;
        p[i] = static_cast<Unorm>(v < 0 ? 0 : (v > kUnormOne ? kUnormOne : v));
      }
      motion_vector(static_cast<MotionPrimitive>((centre * 2 + rng.below(2)) % 12), m);
      const Status s = fw->learn(p, m);
      const int k = ref.learn(test::to_doubles(p), test::to_doubles(m));
      CHECK_EQUAL(ok(s), k >= 0);
    }
    CHECK_EQUAL(ref.categories_a(), fw->categories_a());
    CHECK_EQUAL(ref.categories_b(), fw->categories_b());
    for (std::uint16_t j = 0; j < fw->categories_a(); ++j) {
      CHECK_EQUAL(ref.label(j), fw->label(j));
      for (int i = 0; i < 12; ++i) DOUBLES_EQUAL(ref.weights_a(j)[i], fw->weights_a(j)[i] / 32768.0, 1e-12);
    }
    for (int n = 0; n < 500; ++n) {
      Unorm p[6];
      for (auto& x : p) x = static_cast<Unorm>(rng.below(kUnormOne + 1));
      const Prediction got = fw->predict(p);
      bool familiar = false;
      const int want = ref.predict(test::to_doubles(p), &familiar);
      CHECK_EQUAL(want, got.found() ? static_cast<int>(got.category_b) : -1);
      CHECK_EQUAL(familiar, got.familiar);
    }
  }
}

TEST(FuzzyArtmap, PackedAndScalarOverlapAgree) {
  test::Lcg rng(99);
  for (int n = 0; n < 20000; ++n) {
    Unorm x[12], w[12];
    for (int i = 0; i < 12; ++i) {
      // Include the edges 0 and 32768 (the top bit of a lane) often.
      const std::uint32_t r = rng.below(8);
      x[i] = r == 0 ? 0 : (r == 1 ? kUnormOne : static_cast<Unorm>(rng.below(kUnormOne + 1)));
      const std::uint32_t q = rng.below(8);
      w[i] = q == 0 ? 0 : (q == 1 ? kUnormOne : static_cast<Unorm>(rng.below(kUnormOne + 1)));
    }
    CHECK_EQUAL(artmap::detail::overlap_scalar<12>(x, w), artmap::detail::overlap_packed<12>(x, w));
  }
}
