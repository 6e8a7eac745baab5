// firmware/skill/end_condition.hpp — the insertion's end condition: counted Z- progress, depth and
// the pressed depth (seed 000 §3.2.1: the insertion ends after end_z_minus_motions Z- motions).
//
// The board knows only forces, so the measurement after each Z- decides whether it moved the peg
// (ControllerSettings::z_progress_merit_milli):
//   - moved (free space after it, or F rose by less than the setting): the depth grows by one
//     insertion step, the pressed depth is cleared;
//   - absorbed (F rose by more: the parts took the step, on a chamfer or a rim): the depth stays,
//     the pressed depth grows by one insertion step, and blocked() holds until the next judge().
// A Z+ correction takes one alignment step off the depth and off the pressed depth (never below 0).
// The insertion is finished when the depth reaches end_z_minus_motions insertion steps.
//
// Use, per settled measurement: judge() first (it evaluates the Z- issued before, if any), then
// reached(); when a Z- goes out, z_minus_issued(F of the measurement it was decided on).
// Cost: every function O(1); the object is 28 bytes.
#pragma once

#include <cstdint>

#include "skill/settings.hpp"

namespace ftskill::skill {

class EndCondition {
 public:
  enum class Verdict : std::uint8_t {
    kNone = 0,      // no Z- was under evaluation
    kMoved = 1,     // the Z- moved the peg: counted
    kAbsorbed = 2,  // the parts absorbed it: not counted, pressed deeper
  };

  // Uses insertion_step_um, alignment_step_um (contract > 0, checked by the controller) and
  // z_progress_merit_milli of s.
  explicit EndCondition(const ControllerSettings& s)
      : insertion_step_um_(s.insertion_step_um),
        alignment_step_um_(s.alignment_step_um),
        progress_merit_milli_(s.z_progress_merit_milli) {}

  // A new insertion: no depth, no press, nothing under evaluation.
  void start() {
    depth_um_ = 0;
    blocked_ = false;
    pressed_um_ = 0;
    check_ = false;
  }
  // The peg was repositioned: the Z- under evaluation is not judged and nothing is pressed. The
  // depth and blocked() stay.
  void repositioned() {
    check_ = false;
    pressed_um_ = 0;
  }

  // A Z- went out, decided on a measurement with F = merit_before_milli.
  void z_minus_issued(std::uint32_t merit_before_milli) {
    check_ = true;
    merit_before_milli_ = merit_before_milli;
  }
  // Judges the Z- issued before this measurement (contact: F >= contact threshold; merit: its F).
  Verdict judge(bool contact, std::uint32_t merit_milli);
  // A Z+ correction went out: it lifts the peg by one alignment step.
  void z_plus_issued();
  // The pressed depth, cleared: the lift a take-back makes (ControllerSettings::rim_take_back).
  std::int32_t take_press() {
    const std::int32_t lift = pressed_um_;
    pressed_um_ = 0;
    return lift;
  }

  // Counted progress in whole insertion steps (the status' z_minus_progress).
  std::uint16_t progress() const { return static_cast<std::uint16_t>(depth_um_ / insertion_step_um_); }
  bool reached(std::uint16_t end_z_minus_motions) const {
    return depth_um_ >= static_cast<std::int32_t>(end_z_minus_motions) * insertion_step_um_;
  }
  // The Z- judged last was absorbed (until the next judge()).
  bool blocked() const { return blocked_; }
  // Commanded height below the contact, um (>= 0).
  std::int32_t pressed_um() const { return pressed_um_; }
  std::int32_t depth_um() const { return depth_um_; }

 private:
  std::int32_t insertion_step_um_;
  std::int32_t alignment_step_um_;
  std::uint32_t progress_merit_milli_;
  bool check_ = false;
  bool blocked_ = false;
  std::uint32_t merit_before_milli_ = 0;
  std::int32_t depth_um_ = 0;   // depth the counted Z- made, less the Z+ lifts (>= 0)
  std::int32_t pressed_um_ = 0; // absorbed Z- less the Z+ since (>= 0)
};

}  // namespace ftskill::skill
