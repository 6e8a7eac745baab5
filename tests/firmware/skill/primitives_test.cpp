// firmware/skill/primitives: the ARTb vector read back, and the opposite of every primitive.
#include "skill/primitives.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;

TEST_GROUP(MotionVectors){};

TEST(MotionVectors, PrimitiveFromVectorInvertsTheArtbVector) {
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    const auto m = static_cast<MotionPrimitive>(k);
    Unorm v[6];
    motion_vector(m, v);
    CHECK_EQUAL(k, static_cast<int>(primitive_from_vector(v)));
  }
  const Unorm none[6] = {kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf};
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kNone), static_cast<int>(primitive_from_vector(none)));
  const Unorm rx[6] = {kUnormHalf, kUnormHalf, kUnormHalf, kUnormOne, kUnormHalf, kUnormHalf};  // no such primitive
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kNone), static_cast<int>(primitive_from_vector(rx)));
}

TEST(MotionVectors, OppositeNegatesEveryAxis) {
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    const auto m = static_cast<MotionPrimitive>(k);
    const MotionDirection a = motion_direction(m);
    const MotionDirection b = motion_direction(opposite(m));
    for (int i = 0; i < 6; ++i) CHECK_EQUAL(-a.axis[i], b.axis[i]);
    CHECK_EQUAL(k, static_cast<int>(opposite(opposite(m))));
  }
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kNone), static_cast<int>(opposite(MotionPrimitive::kNone)));
}

TEST(MotionVectors, RotationsAndMotionsAlongZ) {
  int rotations = 0, along_z = 0;
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    const auto m = static_cast<MotionPrimitive>(k);
    const MotionDirection d = motion_direction(m);
    CHECK_EQUAL(d.axis[5] != 0, is_rotation(m));
    CHECK_EQUAL(d.axis[2] != 0, is_along_z(m));
    rotations += is_rotation(m) ? 1 : 0;
    along_z += is_along_z(m) ? 1 : 0;
  }
  CHECK_EQUAL(2, rotations);
  CHECK_EQUAL(2, along_z);
  CHECK_FALSE(is_rotation(MotionPrimitive::kNone));
  CHECK_FALSE(is_along_z(MotionPrimitive::kNone));
}
