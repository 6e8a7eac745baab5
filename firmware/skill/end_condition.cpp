#include "skill/end_condition.hpp"

namespace ftskill::skill {

// The Z- issued before this measurement moved the peg when the contact did not firm up behind it.
EndCondition::Verdict EndCondition::judge(bool contact, std::uint32_t merit_milli) {
  if (!check_) {
    blocked_ = false;
    return Verdict::kNone;
  }
  check_ = false;
  const bool moved = !contact || static_cast<std::uint64_t>(merit_milli) <
                                     static_cast<std::uint64_t>(merit_before_milli_) + progress_merit_milli_;
  blocked_ = !moved;
  if (!moved) {
    // The parts absorbed the step: the commanded height is now that much below the contact.
    // Bounded by the steps of the insertion (max_insertion_motions x insertion_step_um).
    pressed_um_ += insertion_step_um_;
    return Verdict::kAbsorbed;
  }
  pressed_um_ = 0;  // the peg followed the command down
  depth_um_ += insertion_step_um_;
  return Verdict::kMoved;
}

void EndCondition::z_plus_issued() {
  // A Z+ takes back part of the depth the counted Z- made (seed §4.3: 140 Z- motions are
  // three-quarter depth, so what the peg was lifted has to be made again).
  depth_um_ = depth_um_ > alignment_step_um_ ? depth_um_ - alignment_step_um_ : 0;
  pressed_um_ = pressed_um_ > alignment_step_um_ ? pressed_um_ - alignment_step_um_ : 0;
}

}  // namespace ftskill::skill
