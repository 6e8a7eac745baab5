// firmware/skill/pattern_motion_selection.hpp — Pattern-Motion Selection (seed 000 §3.2.1, Fig. 1
// switch SW, Fig. 2 zones): whether a recalled correction is learned on line.
#pragma once

#include <cstdint>

#include "core/motion.hpp"
#include "core/zone.hpp"
#include "skill/settings.hpp"

namespace ftskill::skill {

// The decision's Fig. 2 zone is core/zone.hpp's Zone (the one FT_STATUS carries).

struct SelectionInput {
  std::uint32_t merit_before_milli;
  std::uint32_t merit_after_milli;
  MotionPrimitive motion;  // the recalled correction that was applied
};
struct SelectionDecision {
  Zone zone;
  bool learn;  // close SW: learn the pair and add it to the EKB
};

// Zone: error recovery if either merit >= merit_limit; learning if Eq. (1) holds; else recall.
// learn is true only in the learning zone, for a valid motion not along Z (neither Z+ nor Z-), when
// the peg was not in free space (merit_before >= contact_merit), merit_before >= learn_min_merit
// and online_learning is set. Integer and exact: F_after x 1000 < ratio x F_before in 64 bits. O(1).
SelectionDecision select_pattern_motion(const SelectionInput& in, const ControllerSettings& s);

}  // namespace ftskill::skill
