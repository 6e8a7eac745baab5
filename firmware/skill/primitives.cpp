#include "skill/primitives.hpp"

namespace ftskill::skill {

MotionPrimitive primitive_from_vector(const Unorm v[6]) {
  constexpr Unorm kLow = kUnormOne / 4;
  constexpr Unorm kHigh = kUnormOne - kUnormOne / 4;
  std::int8_t d[6];
  for (int i = 0; i < 6; ++i) d[i] = v[i] < kLow ? -1 : (v[i] > kHigh ? 1 : 0);
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    const auto m = static_cast<MotionPrimitive>(k);
    const MotionDirection md = motion_direction(m);
    bool same = true;
    for (int i = 0; i < 6; ++i) same = same && md.axis[i] == d[i];
    if (same) return m;
  }
  return MotionPrimitive::kNone;
}

MotionPrimitive opposite(MotionPrimitive m) {
  switch (m) {
    case MotionPrimitive::kXPlus: return MotionPrimitive::kXMinus;
    case MotionPrimitive::kXMinus: return MotionPrimitive::kXPlus;
    case MotionPrimitive::kYPlus: return MotionPrimitive::kYMinus;
    case MotionPrimitive::kYMinus: return MotionPrimitive::kYPlus;
    case MotionPrimitive::kZPlus: return MotionPrimitive::kZMinus;
    case MotionPrimitive::kZMinus: return MotionPrimitive::kZPlus;
    case MotionPrimitive::kRzPlus: return MotionPrimitive::kRzMinus;
    case MotionPrimitive::kRzMinus: return MotionPrimitive::kRzPlus;
    case MotionPrimitive::kXPlusYPlus: return MotionPrimitive::kXMinusYMinus;
    case MotionPrimitive::kXPlusYMinus: return MotionPrimitive::kXMinusYPlus;
    case MotionPrimitive::kXMinusYPlus: return MotionPrimitive::kXPlusYMinus;
    case MotionPrimitive::kXMinusYMinus: return MotionPrimitive::kXPlusYPlus;
    case MotionPrimitive::kNone: break;
  }
  return MotionPrimitive::kNone;
}

}  // namespace ftskill::skill
