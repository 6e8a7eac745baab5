// firmware/skill/rim_search.hpp — the rim search of a chamferless insertion
// (ControllerSettings::rim_search).
//
// A rotated chamferless peg lands flat on the rim and its wrench carries no twist (docs/fuzzy.md),
// so no rule names the rotation. After a Z- that the parts absorbed the search starts: the peg
// stays pressed and is turned in alignment steps, first the way of the last rotation (Rz- when
// there was none or it was Rz-), up to rim_search_span_mdeg from the Rz where the search began,
// then the other way to the same span; no step leaves max_recovery_rotation_mdeg of the
// insertion's start. Each measurement whose F is still within rim_release_milli of the blocked
// press (the F of the last absorbed Z-) turns the peg once more. It ends (next() returns kNone and
// active() is false) when F drops by more (the peg started into the hole), when both sweeps are
// made, and when the controller cancels it (a counted Z-, a take-back, a new insertion, a
// reposition). While Mx or My is more than rim_overhang from 0.5 it pauses (kNone, still active):
// that is the side the peg overhangs, and the network's translation goes first.
//
// Cost: every function O(1); the object is 12 bytes.
#pragma once

#include <cstdint>

#include "core/motion.hpp"
#include "skill/measurement_window.hpp"
#include "skill/settings.hpp"

namespace ftskill::skill {

class RimSearch {
 public:
  // The rotation step to make at this measurement instead of the recalled motion, or kNone (no
  // search under way, or paused). chamferless: the insertion uses the chamferless rules (anything
  // else cancels the search, as does rim_search off); absorbed: the Z- judged at this measurement
  // was absorbed; rz_mdeg: the commanded Rz from the insertion's start; last_rotation: the last
  // rotation the insertion made (kNone if none).
  MotionPrimitive next(const Measurement& m, bool chamferless, bool absorbed, std::int32_t rz_mdeg,
                       MotionPrimitive last_rotation, const ControllerSettings& s);
  void cancel() { active_ = false; }
  // A search is under way: what is decided now was found by searching and is not learned.
  bool active() const { return active_; }

 private:
  bool room(MotionPrimitive dir, std::int32_t rz_mdeg, const ControllerSettings& s) const;

  bool active_ = false;
  bool reversed_ = false;  // the second sweep (the other direction) is under way
  MotionPrimitive dir_ = MotionPrimitive::kNone;
  std::int32_t origin_mdeg_ = 0;  // commanded Rz where the search began
  std::uint32_t merit_milli_ = 0; // F of the blocked press
};

}  // namespace ftskill::skill
