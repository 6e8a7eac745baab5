// firmware/skill/primitives.hpp — small facts about the twelve motion primitives the controller
// relies on (the primitives and their ARTb vectors are core/motion.hpp).
#pragma once

#include "core/motion.hpp"

namespace ftskill::skill {

// The primitive whose ARTb vector (core/motion.hpp) is nearest to v: each axis is read as -1 below
// 0.25, +1 above 0.75, else 0; kNone when that direction is no primitive. O(12 x 6).
MotionPrimitive primitive_from_vector(const Unorm v[6]);
// X+ <-> X-, Y+ <-> Y-, Z+ <-> Z-, Rz+ <-> Rz-, X+Y+ <-> X-Y-, X+Y- <-> X-Y+; kNone stays kNone. O(1).
MotionPrimitive opposite(MotionPrimitive m);
constexpr bool is_rotation(MotionPrimitive m) {
  return m == MotionPrimitive::kRzPlus || m == MotionPrimitive::kRzMinus;
}
constexpr bool is_along_z(MotionPrimitive m) {
  return m == MotionPrimitive::kZPlus || m == MotionPrimitive::kZMinus;
}

}  // namespace ftskill::skill
