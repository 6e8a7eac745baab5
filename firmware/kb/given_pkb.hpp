// firmware/kb/given_pkb.hpp — the Given Primitive Knowledge Base (GVN-PKB), shipped as data.
//
// Seed 000 §4.2.1: "The formation of the PKB basically consists of showing the robot how to react
// to individual components of the F/T vector ... The PKB values were obtained normalizing to the
// maximum experienced contact force." The seed's values (its Fig. 6) are not in its text, so this
// base is our reconstruction of that recipe, in the classifier's frame (fuzzy.hpp: the wrench on
// the peg at the TCP, z away from the hole). The values come from contact during an insertion, in
// which the robot always presses along the insertion axis: so every contact entry carries fz at
// its maximum ("pos", as in every contact rule of §4.2.2) and sets ONE more component of the F/T
// vector (two for a diagonal, each at 1/sqrt(2) of full scale) to its maximum, leaving the others
// at 0.5 (zero), and names the motion that yields to it: move along a force, turn along Mz, and
// for the tilting moments the motion the fuzzy rules pair with them (My pos -> X+, Mx neg -> Y+).
// Z+ is the pressing alone (the floor: back off), Z- the pattern with nothing pushing (all 0.5,
// the rules' Z-: keep inserting). An earlier table gave Z- as "fz at its minimum", a pull into the
// hole that no insertion meets, and left fz at zero on every other entry, so every measured
// contact (fz always "pos") was nearest to Z+ or to an entry by index: docs/experiments.md.
// The same table, readable, is docs/data/gvn-pkb.csv (a CLI test checks the two agree); load it
// with load_given_pkb() or `ftskill kb import docs/data/gvn-pkb.csv`.
#pragma once

#include <cstddef>

#include "kb/kb.hpp"

namespace ftskill::kb {

namespace given_values {
constexpr Unorm Z = kUnormHalf;  // zero
constexpr Unorm H = kUnormOne;   // maximum experienced, positive
constexpr Unorm L = 0;           // maximum experienced, negative
constexpr Unorm DH = 27969;      // 0.5 + 0.5 / sqrt(2): a diagonal's component, positive
constexpr Unorm DL = 4799;       // 0.5 - 0.5 / sqrt(2)
}  // namespace given_values

constexpr std::size_t kGivenPkbSize = 16;

constexpr Entry kGivenPkb[kGivenPkbSize] = {
    //  fx                 fy                 fz                 mx                 my                 mz
    {{given_values::H, given_values::Z, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kXPlus},
    {{given_values::L, given_values::Z, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kXMinus},
    {{given_values::Z, given_values::H, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kYPlus},
    {{given_values::Z, given_values::L, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kYMinus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kZPlus},
    {{given_values::Z, given_values::Z, given_values::Z, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kZMinus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::Z, given_values::Z, given_values::H}, MotionPrimitive::kRzPlus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::Z, given_values::Z, given_values::L}, MotionPrimitive::kRzMinus},
    {{given_values::DH, given_values::DH, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kXPlusYPlus},
    {{given_values::DH, given_values::DL, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kXPlusYMinus},
    {{given_values::DL, given_values::DH, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kXMinusYPlus},
    {{given_values::DL, given_values::DL, given_values::H, given_values::Z, given_values::Z, given_values::Z}, MotionPrimitive::kXMinusYMinus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::Z, given_values::H, given_values::Z}, MotionPrimitive::kXPlus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::Z, given_values::L, given_values::Z}, MotionPrimitive::kXMinus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::L, given_values::Z, given_values::Z}, MotionPrimitive::kYPlus},
    {{given_values::Z, given_values::Z, given_values::H, given_values::H, given_values::Z, given_values::Z}, MotionPrimitive::kYMinus},
};

// Replaces kb's content with the GVN-PKB (kind given, source by hand). kFull only if kCapacity
// were below kGivenPkbSize (it is not: static_assert below).
[[nodiscard]] inline Status load_given_pkb(KnowledgeBase& kb) {
  return kb.assign(kGivenPkb, kGivenPkbSize, Kind::kGiven, Source::kByHand);
}
static_assert(kGivenPkbSize <= kCapacity, "the GVN-PKB must fit the store");

}  // namespace ftskill::kb
