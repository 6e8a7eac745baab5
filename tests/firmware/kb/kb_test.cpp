// Tests of firmware/kb: the bounded store, its binary image, and the GVN-PKB data.
#include <array>
#include <cstdint>
#include <cstring>

#include "core/crc.hpp"
#include "kb/given_pkb.hpp"
#include "kb/kb.hpp"
#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::kb;

namespace {

NormalisedWrench pattern(Unorm base) {
  return {base, static_cast<Unorm>(base + 1), static_cast<Unorm>(base + 2), static_cast<Unorm>(base + 3),
          static_cast<Unorm>(base + 4), static_cast<Unorm>(base + 5)};
}

std::uint8_t g_image[kMaxImageSize + 8];

// Recomputes the CRC of an image after a deliberate edit, so a test reaches the checks after it.
void reseal(std::uint8_t* image, std::size_t size) {
  std::uint32_t crc = crc32_update(0xFFFFFFFFu, image, 16);
  crc = crc32_update(crc, image + kHeaderSize, size - kHeaderSize) ^ 0xFFFFFFFFu;
  for (int i = 0; i < 4; ++i) image[16 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace

TEST_GROUP(KnowledgeBase) {
  KnowledgeBase kb;
  std::size_t fill(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(ok(kb.add(pattern(static_cast<Unorm>(100 * i)), static_cast<MotionPrimitive>(i % 12))));
    }
    return n;
  }
  std::size_t image_of(const KnowledgeBase& k) {
    const Result<std::size_t> r = k.serialise(g_image, sizeof g_image);
    CHECK(r.ok());
    return r.value();
  }
};

TEST(KnowledgeBase, StoresPairsInOrder) {
  fill(3);
  LONGS_EQUAL(3, kb.size());
  CHECK(kb.entry(1).pattern == pattern(100));
  CHECK(kb.entry(2).motion == MotionPrimitive::kYPlus);
  LONGS_EQUAL(1, kb.count(MotionPrimitive::kXMinus));
  LONGS_EQUAL(0, kb.count(MotionPrimitive::kRzMinus));
}

TEST(KnowledgeBase, FullStoreRefusesAndNeverOverwrites) {
  fill(kCapacity);
  CHECK(kb.full());
  CHECK(kb.add(pattern(7), MotionPrimitive::kZMinus) == Status::kFull);
  LONGS_EQUAL(kCapacity, kb.size());
  CHECK(kb.entry(0).pattern == pattern(0));
  CHECK(kb.entry(kCapacity - 1).pattern == pattern(static_cast<Unorm>(100 * (kCapacity - 1))));
  LONGS_EQUAL(1, kb.refused_adds());
}

TEST(KnowledgeBase, RefusesNoMotionAndComponentsAboveOne) {
  CHECK(kb.add(pattern(0), MotionPrimitive::kNone) == Status::kInvalidArgument);
  CHECK(kb.add(pattern(0), static_cast<MotionPrimitive>(12)) == Status::kInvalidArgument);
  NormalisedWrench p = pattern(0);
  p[3] = static_cast<Unorm>(kUnormOne + 1);
  CHECK(kb.add(p, MotionPrimitive::kXPlus) == Status::kInvalidArgument);
  LONGS_EQUAL(0, kb.size());
  LONGS_EQUAL(3, kb.refused_adds());
}

TEST(KnowledgeBase, EntryPastTheEndIsAContractViolation) {
  fill(1);
  test::expect_contract_violation();
  (void)kb.entry(1);
}

TEST(KnowledgeBase, ImageRoundTripsContentKindAndSource) {
  kb.set_origin(Kind::kAcquired, Source::kChamferlessRules);
  fill(12);
  const std::size_t n = image_of(kb);
  LONGS_EQUAL(image_size_for(12), n);
  KnowledgeBase copy(Kind::kGiven, Source::kByHand);
  CHECK(copy.parse(g_image, n) == ImageError::kOk);
  LONGS_EQUAL(12, copy.size());
  CHECK(copy.kind() == Kind::kAcquired);
  CHECK(copy.source() == Source::kChamferlessRules);
  for (std::size_t i = 0; i < 12; ++i) {
    CHECK(copy.entry(i).pattern == kb.entry(i).pattern);
    CHECK(copy.entry(i).motion == kb.entry(i).motion);
  }
}

TEST(KnowledgeBase, ImageHeaderIsTheDocumentedLayout) {
  kb.set_origin(Kind::kEnhanced, Source::kChamferedRules);
  CHECK(ok(kb.add({kUnormOne, 0, kUnormHalf, 1, 2, 3}, MotionPrimitive::kXMinusYMinus)));
  const std::size_t n = image_of(kb);
  LONGS_EQUAL(33, n);
  MEMCMP_EQUAL("FTKB", g_image, 4);
  LONGS_EQUAL(1, g_image[4] | (g_image[5] << 8));
  LONGS_EQUAL(20, g_image[6] | (g_image[7] << 8));
  LONGS_EQUAL(2, g_image[8]);
  LONGS_EQUAL(0, g_image[9]);
  LONGS_EQUAL(1, g_image[10] | (g_image[11] << 8));
  LONGS_EQUAL(13, g_image[12] | (g_image[13] << 8));
  LONGS_EQUAL(0x00, g_image[20]);  // fx = 32768 little-endian
  LONGS_EQUAL(0x80, g_image[21]);
  LONGS_EQUAL(0x00, g_image[24]);  // fz = 16384
  LONGS_EQUAL(0x40, g_image[25]);
  LONGS_EQUAL(1, g_image[26]);     // mx = 1
  LONGS_EQUAL(11, g_image[32]);
  // The CRC-32 covers bytes [0,16) and the entries, as documented.
  std::uint8_t covered[16 + 13];
  std::memcpy(covered, g_image, 16);
  std::memcpy(covered + 16, g_image + 20, 13);
  const std::uint32_t crc = crc32(covered, sizeof covered);
  LONGS_EQUAL(crc, static_cast<std::uint32_t>(g_image[16] | (g_image[17] << 8) | (g_image[18] << 16)) |
                       (static_cast<std::uint32_t>(g_image[19]) << 24));
}

TEST(KnowledgeBase, SerialiseIntoATooSmallBufferWritesNothing) {
  fill(2);
  std::uint8_t small[30];
  std::memset(small, 0xAA, sizeof small);
  CHECK(kb.serialise(small, sizeof small).status() == Status::kOutOfRange);
  for (std::uint8_t b : small) LONGS_EQUAL(0xAA, b);
}

TEST(KnowledgeBase, EveryCorruptionIsRefusedWithItsReasonAndTheContentKept) {
  fill(5);
  const std::size_t n = image_of(kb);
  KnowledgeBase target(Kind::kGiven, Source::kByHand);
  CHECK(ok(target.add(pattern(9), MotionPrimitive::kRzPlus)));
  auto refused = [&](ImageError expected, std::size_t size) {
    CHECK_EQUAL(static_cast<int>(expected), static_cast<int>(target.parse(g_image, size)));
    LONGS_EQUAL(1, target.size());
    CHECK(target.entry(0).pattern == pattern(9));
    CHECK(target.kind() == Kind::kGiven);
    const std::size_t again = image_of(kb);  // restore the good image
    LONGS_EQUAL(n, again);
  };
  refused(ImageError::kTruncated, 19);
  g_image[0] = 'X';
  refused(ImageError::kBadMagic, n);
  g_image[4] = 2;
  refused(ImageError::kUnsupportedVersion, n);
  g_image[12] = 14;
  refused(ImageError::kBadLayout, n);
  g_image[8] = 3;
  refused(ImageError::kBadMetadata, n);
  g_image[9] = 7;
  refused(ImageError::kBadMetadata, n);
  g_image[10] = static_cast<std::uint8_t>(kCapacity + 1);
  refused(ImageError::kTooManyEntries, n);
  refused(ImageError::kLengthMismatch, n - 1);
  refused(ImageError::kLengthMismatch, n + 1);
  g_image[25] ^= 0x01;  // one bit of an entry
  refused(ImageError::kCrcMismatch, n);
  g_image[17] ^= 0x80;  // one bit of the CRC itself
  refused(ImageError::kCrcMismatch, n);
  g_image[20 + 12] = 12;  // motion code outside 0..11, CRC made to match
  reseal(g_image, n);
  refused(ImageError::kBadEntry, n);
  g_image[20] = 0x01;  // fx = 32769 > 1.0
  g_image[21] = 0x80;
  reseal(g_image, n);
  refused(ImageError::kBadEntry, n);
  CHECK(target.parse(g_image, n) == ImageError::kOk);  // the untouched image is accepted
  LONGS_EQUAL(5, target.size());
}

TEST(KnowledgeBase, AnEmptyStoreHasAValidImage) {
  const std::size_t n = image_of(kb);
  LONGS_EQUAL(kHeaderSize, n);
  KnowledgeBase copy;
  CHECK(ok(copy.add(pattern(1), MotionPrimitive::kXPlus)));
  CHECK(copy.parse(g_image, n) == ImageError::kOk);
  CHECK(copy.empty());
}

TEST(KnowledgeBase, AssignIsAllOrNothing) {
  fill(2);
  Entry e[3] = {{pattern(1), MotionPrimitive::kXPlus}, {pattern(2), MotionPrimitive::kNone}, {pattern(3), MotionPrimitive::kYPlus}};
  CHECK(kb.assign(e, 3, Kind::kGiven, Source::kByHand) == Status::kInvalidArgument);
  LONGS_EQUAL(2, kb.size());
  CHECK(kb.kind() == Kind::kAcquired);
  e[1].motion = MotionPrimitive::kZMinus;
  CHECK(ok(kb.assign(e, 3, Kind::kGiven, Source::kByHand)));
  LONGS_EQUAL(3, kb.size());
  CHECK(kb.kind() == Kind::kGiven);
}

TEST(KnowledgeBase, NamesOfKindAndSourceRoundTrip) {
  Kind k = Kind::kGiven;
  CHECK(parse_kind("enhanced", k) && k == Kind::kEnhanced);
  CHECK_FALSE(parse_kind("enhance", k));
  Source s = Source::kByHand;
  CHECK(parse_source("chamferless", s) && s == Source::kChamferlessRules);
  CHECK(parse_source("hand", s) && s == Source::kByHand);
  CHECK_FALSE(parse_source("", s));
}

TEST_GROUP(GivenPkb){};

TEST(GivenPkb, LoadsAsAGivenBaseCoveringEveryPrimitive) {
  KnowledgeBase kb;
  CHECK(ok(load_given_pkb(kb)));
  LONGS_EQUAL(kGivenPkbSize, kb.size());
  CHECK(kb.kind() == Kind::kGiven);
  CHECK(kb.source() == Source::kByHand);
  for (int m = 0; m < kMotionPrimitiveCount; ++m) CHECK(kb.count(static_cast<MotionPrimitive>(m)) >= 1);
}

TEST(GivenPkb, EachContactEntryPressesAndShowsOneComponentOrOneDiagonalOfTheFtVector) {
  // "showing the robot how to react to individual components of the F/T vector" (seed 000 §4.2.1),
  // with values "normalizing to the maximum experienced contact force": in contact the robot
  // presses along the insertion axis, so every entry but Z- has fz at its maximum (as every
  // contact rule of §4.2.2 has fz "pos") and one more component (two for a diagonal).
  for (const Entry& e : kGivenPkb) {
    int off_zero = 0;
    for (std::size_t i = 0; i < 6; ++i) off_zero += (i != 2 && e.pattern[i] != kUnormHalf) ? 1 : 0;
    if (e.motion == MotionPrimitive::kZMinus) {
      LONGS_EQUAL(kUnormHalf, e.pattern[2]);  // nothing pushes: keep inserting (the rules' Z-)
      LONGS_EQUAL(0, off_zero);
      continue;
    }
    LONGS_EQUAL(kUnormOne, e.pattern[2]);
    const bool diagonal = e.motion >= MotionPrimitive::kXPlusYPlus && e.motion <= MotionPrimitive::kXMinusYMinus;
    LONGS_EQUAL(e.motion == MotionPrimitive::kZPlus ? 0 : (diagonal ? 2 : 1), off_zero);
    // The lateral force entries yield to the force: the motion's direction has the force's sign.
    const MotionDirection d = motion_direction(e.motion);
    for (int axis : {0, 1}) {
      if (e.pattern[static_cast<std::size_t>(axis)] != kUnormHalf) {
        LONGS_EQUAL(e.pattern[static_cast<std::size_t>(axis)] > kUnormHalf ? 1 : -1, d.axis[axis]);
      }
    }
  }
}

TEST(GivenPkb, ZMinusIsTheOnlyFreeSpaceEntry) {
  std::size_t free_space = 0;
  for (const Entry& e : kGivenPkb) {
    bool all_zero = true;
    for (Unorm v : e.pattern) all_zero = all_zero && v == kUnormHalf;
    if (all_zero) {
      ++free_space;
      CHECK(e.motion == MotionPrimitive::kZMinus);
    }
  }
  LONGS_EQUAL(1, free_space);
}

TEST(GivenPkb, ItsImageRoundTrips) {
  KnowledgeBase kb;
  CHECK(ok(load_given_pkb(kb)));
  const Result<std::size_t> n = kb.serialise(g_image, sizeof g_image);
  CHECK(n.ok());
  KnowledgeBase copy;
  CHECK(copy.parse(g_image, n.value()) == ImageError::kOk);
  LONGS_EQUAL(kGivenPkbSize, copy.size());
  CHECK(copy.kind() == Kind::kGiven);
}
