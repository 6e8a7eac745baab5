#include <cmath>
#include <cstdint>

#include "core/motion.hpp"
#include "core/unorm.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(Unorm){};

TEST(Unorm, ConversionsClipRoundAndMapHalfExactly) {
  CHECK_EQUAL(kUnormHalf, unorm_from_float(0.5f));
  CHECK_EQUAL(0, unorm_from_float(-3.0f));
  CHECK_EQUAL(kUnormOne, unorm_from_float(7.0f));
  CHECK_EQUAL(0, unorm_from_float(std::nanf("")));
  for (int i = 0; i <= 1000; ++i) {
    const float x = static_cast<float>(i) / 1000.0f;
    CHECK_TRUE(std::fabs(unorm_to_float(unorm_from_float(x)) - x) <= 0.5f / kUnormOne + 1e-7f);
  }
}

TEST(Unorm, MultiplyMatchesFloatWithinHalfAStep) {
  for (std::uint32_t a = 0; a <= kUnormOne; a += 1237) {
    for (std::uint32_t b = 0; b <= kUnormOne; b += 977) {
      const double exact = static_cast<double>(a) * b / kUnormOne;
      const Unorm got = unorm_mul(static_cast<Unorm>(a), static_cast<Unorm>(b));
      CHECK_TRUE(std::fabs(got - exact) <= 0.5);
    }
  }
  CHECK_EQUAL(kUnormOne, unorm_mul(kUnormOne, kUnormOne));
  CHECK_EQUAL(kUnormOne - 1000, unorm_complement(1000));
}

TEST_GROUP(MotionPrimitive){};

TEST(MotionPrimitive, NamesRoundTripInTheSeedsOrder) {
  const char* expected[] = {"X+", "X-", "Y+", "Y-", "Z+", "Z-", "Rz+", "Rz-", "X+Y+", "X+Y-", "X-Y+", "X-Y-"};
  for (int i = 0; i < kMotionPrimitiveCount; ++i) {
    STRCMP_EQUAL(expected[i], to_string(static_cast<MotionPrimitive>(i)));
    MotionPrimitive m = MotionPrimitive::kNone;
    CHECK_TRUE(parse_primitive(expected[i], m));
    CHECK_EQUAL(i, static_cast<int>(m));
  }
  MotionPrimitive m = MotionPrimitive::kXPlus;
  CHECK_FALSE(parse_primitive("X", m));
  CHECK_FALSE(parse_primitive("X+Y", m));
  CHECK_FALSE(parse_primitive("Z++", m));
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kXPlus), static_cast<int>(m));
}

TEST(MotionPrimitive, MotionVectorIsHalfForNoMotionOneForPositiveZeroForNegative) {
  Unorm v[6];
  motion_vector(MotionPrimitive::kXPlusYMinus, v);
  CHECK_EQUAL(kUnormOne, v[0]);
  CHECK_EQUAL(0, v[1]);
  for (int i = 2; i < 6; ++i) CHECK_EQUAL(kUnormHalf, v[i]);
  motion_vector(MotionPrimitive::kRzMinus, v);
  CHECK_EQUAL(0, v[5]);
  CHECK_EQUAL(kUnormHalf, v[0]);
}
