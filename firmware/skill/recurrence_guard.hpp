// firmware/skill/recurrence_guard.hpp — the recurrence guard of an insertion (seed 000 §4.3: with
// the NNC "erratic motions do not recur"): dead reckoning of the commanded pose, the window of
// recently visited poses, and the replacement of a motion that would return to one of them.
//
// The guard keeps the commanded pose (x, y, z in um, Rz in mdeg) from the start of the insertion,
// and the poses of the last kRecurrenceWindow decisions since the last counted Z-. Per contact
// decision, avoid() replaces the recalled motion m when ControllerSettings::rotate_on_recurrence
// is set and
//   - m would return to a remembered pose (X+ then X-, the 3-cycle X- / X+Y- / Y+, ...), or
//   - m is a Z- right after one the parts absorbed (it would only press harder), or
//   - m is the rotation that just wound up Mz (rotation_check()),
// by the first candidate, best first, that leads to a pose not remembered: the rotation the
// measured Mz asks for, the translation along the measured lateral force, the other rotation, the
// eight translations in the seed's order (without a clear Mz the lateral force goes first). The
// rotation a clear Mz asks for may return to a remembered pose, but not straight back after its
// opposite; no rotation candidate leaves max_recovery_rotation_mdeg of the start or repeats the
// blocked rotation. With rotation_runs, a recurrence that chose the rotation Mz asks for starts a
// run: recalled translations become further steps of it while Mz keeps its sign.
//
// Use, per contact decision: rotation_check() once per measurement, then avoid() (or remember()
// when another part, the rim search, chose the motion), then made() with the motion that goes out.
// Free-space steps go through descended(), take-backs through lifted(). A counted Z-
// (progressed()) forgets the window and ends a run.
//
// Cost: avoid() O(11 candidates x kRecurrenceWindow); the rest O(1). No allocation; the object is
// 288 bytes on the board.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "core/percept.hpp"
#include "skill/settings.hpp"

namespace ftskill::skill {

class RecurrenceGuard {
 public:
  static constexpr std::size_t kRecurrenceWindow = 16;  // commanded poses remembered

  // A new insertion: the pose is the origin, nothing is remembered, no rotation made.
  void start();
  // The peg went deeper (a counted Z-): earlier poses are no recurrences; a rotation run ends.
  void progressed();
  // The peg was repositioned: the window counts no poses. The slot the next pose is written to is
  // not rewound (as before the controller was split; see docs/controller.md, "Recurring contact
  // states").
  void repositioned() { count_ = 0; }

  // Whether the last rotation wound up Mz (|Mz| grew by more than rotation_block_mNm in contact);
  // that rotation is then blocked for this decision. Call once per measurement, before avoid().
  void rotation_check(bool contact, std::int32_t mz_mNm, const ControllerSettings& s);

  // The motion to make instead of m (m itself when nothing recurs); remembers the current pose.
  // pattern is the measurement m was recalled for; absorbed: the Z- judged last was absorbed.
  MotionPrimitive avoid(MotionPrimitive m, const NormalisedWrench& pattern, bool absorbed, const ControllerSettings& s);
  // Remembers the current pose without judging a motion.
  void remember();

  // m goes out as a contact decision (measured Mz mz_mNm): the pose follows it.
  void made(MotionPrimitive m, std::int32_t mz_mNm, const ControllerSettings& s);
  // A free-space Z- goes out: remembered, then the pose follows it.
  void descended(const ControllerSettings& s);
  // A take-back Z+ of lift_um goes out (measured Mz mz_mNm): remembered, then the pose follows.
  void lifted(std::int32_t lift_um, std::int32_t mz_mNm);

  std::int32_t rz_mdeg() const { return pose_[3]; }  // commanded Rz from the start
  MotionPrimitive last_rotation() const { return last_rotation_; }
  // Whether the pose after m from the current pose is in the window.
  bool visited(MotionPrimitive m, const ControllerSettings& s) const;

 private:
  void step_pose(MotionPrimitive m, const ControllerSettings& s, std::int32_t out[4]) const;
  MotionPrimitive replacement(MotionPrimitive m, const NormalisedWrench& pattern, const ControllerSettings& s);
  bool within_bound(MotionPrimitive c, const ControllerSettings& s) const;

  std::int32_t pose_[4] = {0, 0, 0, 0};  // x, y, z (um), Rz (mdeg)
  std::int32_t visited_[kRecurrenceWindow][4] = {};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  MotionPrimitive last_rotation_ = MotionPrimitive::kNone;
  MotionPrimitive last_motion_ = MotionPrimitive::kNone;      // the last decision's motion
  MotionPrimitive rotation_run_ = MotionPrimitive::kNone;     // the rotation jam being turned out
  MotionPrimitive rotation_blocked_ = MotionPrimitive::kNone; // the last rotation wound up Mz
  std::int32_t mz_before_ = 0;  // Mz (mN·m) of the measurement the last motion was decided on
};

}  // namespace ftskill::skill
