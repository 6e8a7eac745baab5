// The SECF classifier (secf_classifier.hpp): its normalisation, its answers on trained SECFs,
// "unclassified" (far from everything, empty network, flagged sample), what "full" does, and the
// classifier image (round trip and each refusal, all or nothing).
#include "secf/secf_classifier.hpp"

#include <memory>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "secf_test_skill.hpp"

using namespace ftskill;
using namespace ftskill::secf;
using ftskill::secf::test::train_three;
using ftskill::secf::test::wrench;

TEST_GROUP(SecfClassifier) {
  std::unique_ptr<SecfClassifier> c = std::make_unique<SecfClassifier>();
};

TEST(SecfClassifier, NormalisesAgainstItsOwnFullScalesWithZeroAtOneHalfAndClips) {
  ClassifierSettings raw;
  raw.direction_floor = 0;
  CHECK(ok(c->configure(raw)));
  const NormalisedWrench w = wrench(*c, 10.0, -20.0, 45.0, 0.4, -0.8, 0.0);  // 20 N, 0.8 N m full scales
  LONGS_EQUAL(kUnormHalf + kUnormHalf / 2, w[0]);
  LONGS_EQUAL(0, w[1]);
  LONGS_EQUAL(kUnormOne, w[2]);
  LONGS_EQUAL(kUnormHalf + kUnormHalf / 2, w[3]);
  LONGS_EQUAL(0, w[4]);
  LONGS_EQUAL(kUnormHalf, w[5]);
}

TEST(SecfClassifier, TakesTheWrenchsDirectionSoOneContactAtTwoForcesIsOnePattern) {
  const NormalisedWrench light = wrench(*c, 0, 0, 3.0, 0, 0.06, 0), firm = wrench(*c, 0, 0, 9.0, 0, 0.18, 0);
  for (int i = 0; i < 6; ++i) CHECK(light[i] >= firm[i] - 2 && light[i] <= firm[i] + 2);  // rounding
  const NormalisedWrench w = wrench(*c, 0, 0, 4.0, 0, 0, 0);
  LONGS_EQUAL(kUnormOne, w[2]);  // the direction has length 0.5
  // below the direction floor (1.2 N at 20 N full scale): the zero wrench, no contact
  CHECK(wrench(*c, 0.5, 0, 0.8, 0, 0, 0) == NormalisedWrench{});
}

TEST(SecfClassifier, AnswersTheSecfATrainedWrenchWasLearnedAs) {
  train_three(*c);
  LONGS_EQUAL(static_cast<int>(Secf::kNoContact), c->classify(wrench(*c, 0.05, -0.05, 0.05, 0, 0, 0)).secf);
  LONGS_EQUAL(static_cast<int>(Secf::kBottom), c->classify(wrench(*c, 0.1, 0, 6.5, 0, 0.01, 0)).secf);
  LONGS_EQUAL(static_cast<int>(Secf::kRightSide), c->classify(wrench(*c, -5.5, 0.1, 0, 0, 0.11, 0)).secf);
}

TEST(SecfClassifier, WrenchFarFromEverythingTrainedIsUnclassified) {
  train_three(*c);
  const Classification k = c->classify(wrench(*c, 0, 15, -15, -0.7, 0, 0.7));
  LONGS_EQUAL(kUnclassified, k.secf);
  CHECK(k.category != artmap::kNoCategory);  // there was a best category, too far from its box
  CHECK(k.distance > 6u * c->settings().recall_distance);
}

TEST(SecfClassifier, EmptyNetworkAndFlaggedSampleAreUnclassified) {
  LONGS_EQUAL(kUnclassified, c->classify(wrench(*c, 0, 0, 6, 0, 0, 0)).secf);
  train_three(*c);
  Percept p;
  p.force_mN[2] = 6000;
  LONGS_EQUAL(static_cast<int>(Secf::kBottom), c->classify(p).secf);
  p.sensor_ok = false;
  LONGS_EQUAL(kUnclassified, c->classify(p).secf);
}

TEST(SecfClassifier, FullNetworkRefusesANewCategoryChangesNothingAndKeepsAnswering) {
  ClassifierSettings s;
  s.training_vigilance = kUnormOne;  // every new pattern needs its own category
  s.direction_floor = 0;             // raw wrenches: each fx its own pattern
  CHECK(ok(c->configure(s)));
  for (int i = 0; i < kCategories; ++i) {
    CHECK(ok(c->learn(wrench(*c, -10.0 + 0.15 * i, 0, 0, 0, 0, 0), static_cast<std::uint8_t>(i % 3))));
  }
  LONGS_EQUAL(kCategories, c->categories());
  CHECK(c->learn(wrench(*c, 0, 0, 9.0, 0, 0, 0), 1) == Status::kFull);
  LONGS_EQUAL(kCategories, c->categories());
  LONGS_EQUAL(1, c->diagnostics().refused);
  LONGS_EQUAL(0, c->classify(wrench(*c, -10.0, 0, 0, 0, 0, 0)).secf);
}

TEST(SecfClassifier, RefusesAnInvalidSecfAndInvalidSettings) {
  CHECK(c->learn(wrench(*c, 0, 0, 0, 0, 0, 0), kSecfCount) == Status::kInvalidArgument);
  ClassifierSettings s;
  s.force_full_scale_mN = 0;
  CHECK(c->configure(s) == Status::kInvalidArgument);
  LONGS_EQUAL(20000, c->settings().force_full_scale_mN);
}

TEST(SecfClassifier, ImageRoundTripKeepsScalesVigilanceAndAnswers) {
  ClassifierSettings s;
  s.force_full_scale_mN = 25000;
  s.recall_distance = unorm_from_float(0.08f);
  CHECK(ok(c->configure(s)));
  train_three(*c);
  std::vector<std::uint8_t> b(c->image_size());
  std::size_t n = 0;
  CHECK(ok(c->encode(b.data(), b.size(), n)));
  LONGS_EQUAL(b.size(), n);
  auto d = std::make_unique<SecfClassifier>();
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kNone), static_cast<int>(d->decode(b.data(), b.size())));
  LONGS_EQUAL(25000, d->settings().force_full_scale_mN);
  LONGS_EQUAL(s.recall_distance, d->settings().recall_distance);
  LONGS_EQUAL(c->categories(), d->categories());
  const NormalisedWrench probe = wrench(*c, -5.5, 0.1, 0, 0, 0.11, 0);
  LONGS_EQUAL(c->classify(probe).secf, d->classify(probe).secf);
}

TEST(SecfClassifier, EachImageRefusalIsItsOwnAndLeavesTheClassifierUnchanged) {
  train_three(*c);
  std::vector<std::uint8_t> good(c->image_size());
  std::size_t n = 0;
  CHECK(ok(c->encode(good.data(), good.size(), n)));
  auto d = std::make_unique<SecfClassifier>();
  auto refusal = [&](std::vector<std::uint8_t> b, bool fix_crc) {
    if (fix_crc) put_le32(b.data() + b.size() - 4, crc32(b.data(), b.size() - 4));
    return static_cast<int>(d->decode(b.data(), b.size()));
  };
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kTooShort), refusal(std::vector<std::uint8_t>(good.begin(), good.begin() + 10), false));
  std::vector<std::uint8_t> b = good;
  b[0] ^= 1;
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kBadMagic), refusal(b, true));
  b = good;
  b[4] = 9;
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kVersion), refusal(b, true));
  b = good;
  b[6] = 9;
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kSecfSet), refusal(b, true));
  b = good;
  b.push_back(0);
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kSize), refusal(b, false));
  b = good;
  b[30] ^= 1;
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kCrc), refusal(b, false));
  b = good;
  put_le32(b.data() + 12, 0);
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kInvalidField), refusal(b, true));
  b = good;
  put_le16(b.data() + kClassifierHeaderBytes + 6, 200);  // used_a beyond the capacity
  LONGS_EQUAL(static_cast<int>(ClassifierRefusal::kWeights), refusal(b, true));
  LONGS_EQUAL(0, d->categories());
}
