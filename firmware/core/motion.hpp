// firmware/core/motion.hpp — the twelve motion primitives, in the seed's order (docs/conventions.md,
// "Motion primitives").
//
// Seed 000 numbers them X+, X-, Y+, Y-, Z+, Z-, Rz+, Rz-, X+Y+, X+Y-, X-Y+, X-Y-; the enum values
// are that order from 0 and are what CAN frames and knowledge-base images carry. kNone is "no
// motion" (no rule fired); it is never sent as a correction.
// ARTMAP's ARTb input is the 6-component motion vector (x, y, z, rx, ry, rz) with 0.5 = no motion,
// 1 = positive, 0 = negative (seed 000: I_b = 6); rx and ry are always 0.5. The application gives
// each primitive its own ARTb class instead (docs/conventions.md, "ARTb motion vector").
#pragma once

#include <cstdint>

#include "core/unorm.hpp"

namespace ftskill {

enum class MotionPrimitive : std::uint8_t {
  kXPlus = 0,
  kXMinus = 1,
  kYPlus = 2,
  kYMinus = 3,
  kZPlus = 4,
  kZMinus = 5,
  kRzPlus = 6,
  kRzMinus = 7,
  kXPlusYPlus = 8,
  kXPlusYMinus = 9,
  kXMinusYPlus = 10,
  kXMinusYMinus = 11,
  kNone = 0xFF,
};

constexpr int kMotionPrimitiveCount = 12;

// What a motion is for, as FT_MOTION.Phase carries it (the wire code is the enum's value; the
// names are the DBC's, to_string below). A strategy says it with every motion it asks for.
enum class MotionPhase : std::uint8_t { kAlignment = 0, kInsertion = 1, kExploration = 2, kRecovery = 3 };
constexpr std::uint8_t kMotionPhaseCount = 4;

// The DBC's names ("exploration"); "invalid" outside the enum. O(1).
constexpr const char* to_string(MotionPhase p) {
  switch (p) {
    case MotionPhase::kAlignment: return "alignment";
    case MotionPhase::kInsertion: return "insertion";
    case MotionPhase::kExploration: return "exploration";
    case MotionPhase::kRecovery: return "recovery";
  }
  return "invalid";
}

// Direction of each primitive per axis (x, y, z, rx, ry, rz): -1, 0 or +1.
struct MotionDirection {
  std::int8_t axis[6];
};

constexpr MotionDirection motion_direction(MotionPrimitive m) {
  switch (m) {
    case MotionPrimitive::kXPlus: return {{1, 0, 0, 0, 0, 0}};
    case MotionPrimitive::kXMinus: return {{-1, 0, 0, 0, 0, 0}};
    case MotionPrimitive::kYPlus: return {{0, 1, 0, 0, 0, 0}};
    case MotionPrimitive::kYMinus: return {{0, -1, 0, 0, 0, 0}};
    case MotionPrimitive::kZPlus: return {{0, 0, 1, 0, 0, 0}};
    case MotionPrimitive::kZMinus: return {{0, 0, -1, 0, 0, 0}};
    case MotionPrimitive::kRzPlus: return {{0, 0, 0, 0, 0, 1}};
    case MotionPrimitive::kRzMinus: return {{0, 0, 0, 0, 0, -1}};
    case MotionPrimitive::kXPlusYPlus: return {{1, 1, 0, 0, 0, 0}};
    case MotionPrimitive::kXPlusYMinus: return {{1, -1, 0, 0, 0, 0}};
    case MotionPrimitive::kXMinusYPlus: return {{-1, 1, 0, 0, 0, 0}};
    case MotionPrimitive::kXMinusYMinus: return {{-1, -1, 0, 0, 0, 0}};
    case MotionPrimitive::kNone: break;
  }
  return {{0, 0, 0, 0, 0, 0}};
}

// The ARTb input vector of a primitive: 0.5 + 0.5 * direction, per axis.
inline void motion_vector(MotionPrimitive m, Unorm out[6]) {
  const MotionDirection d = motion_direction(m);
  for (int i = 0; i < 6; ++i) {
    out[i] = d.axis[i] > 0 ? kUnormOne : (d.axis[i] < 0 ? Unorm{0} : kUnormHalf);
  }
}

constexpr bool is_valid_primitive(std::uint8_t code) { return code < kMotionPrimitiveCount; }

// "X+", "X-Y+", ..., "none" for kNone; "invalid" for anything else.
constexpr const char* to_string(MotionPrimitive m) {
  switch (m) {
    case MotionPrimitive::kXPlus: return "X+";
    case MotionPrimitive::kXMinus: return "X-";
    case MotionPrimitive::kYPlus: return "Y+";
    case MotionPrimitive::kYMinus: return "Y-";
    case MotionPrimitive::kZPlus: return "Z+";
    case MotionPrimitive::kZMinus: return "Z-";
    case MotionPrimitive::kRzPlus: return "Rz+";
    case MotionPrimitive::kRzMinus: return "Rz-";
    case MotionPrimitive::kXPlusYPlus: return "X+Y+";
    case MotionPrimitive::kXPlusYMinus: return "X+Y-";
    case MotionPrimitive::kXMinusYPlus: return "X-Y+";
    case MotionPrimitive::kXMinusYMinus: return "X-Y-";
    case MotionPrimitive::kNone: return "none";
  }
  return "invalid";
}

// Parses the spelling of to_string(); returns false (out unchanged) for anything else.
constexpr bool parse_primitive(const char* s, MotionPrimitive& out) {
  for (int i = 0; i < kMotionPrimitiveCount; ++i) {
    const char* name = to_string(static_cast<MotionPrimitive>(i));
    int k = 0;
    while (name[k] != '\0' && s[k] == name[k]) ++k;
    if (name[k] == '\0' && s[k] == '\0') {
      out = static_cast<MotionPrimitive>(i);
      return true;
    }
  }
  return false;
}

}  // namespace ftskill
