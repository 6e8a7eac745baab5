#include "skill/recurrence_guard.hpp"

#include "skill/primitives.hpp"

namespace ftskill::skill {

namespace {

// The sign of component i of the pattern, outside the dead band around zero (0.5).
int sign_of(const NormalisedWrench& p, int i, Unorm deadband) {
  const std::int32_t v = static_cast<std::int32_t>(p.v[i]) - static_cast<std::int32_t>(kUnormHalf);
  const std::int32_t band = static_cast<std::int32_t>(deadband);
  return v > band ? 1 : (v < -band ? -1 : 0);
}

// The translation along a lateral force with signs sx, sy (the GVN-PKB's and the rules' "move along
// a force"); kNone when neither has a sign.
MotionPrimitive lateral_of(int sx, int sy) {
  if (sx > 0) {
    return sy > 0 ? MotionPrimitive::kXPlusYPlus : (sy < 0 ? MotionPrimitive::kXPlusYMinus : MotionPrimitive::kXPlus);
  }
  if (sx < 0) {
    return sy > 0 ? MotionPrimitive::kXMinusYPlus : (sy < 0 ? MotionPrimitive::kXMinusYMinus : MotionPrimitive::kXMinus);
  }
  if (sy != 0) return sy > 0 ? MotionPrimitive::kYPlus : MotionPrimitive::kYMinus;
  return MotionPrimitive::kNone;
}

}  // namespace

void RecurrenceGuard::start() {
  for (std::int32_t& a : pose_) a = 0;
  count_ = 0;
  next_ = 0;
  last_rotation_ = MotionPrimitive::kNone;
  last_motion_ = MotionPrimitive::kNone;
  rotation_run_ = MotionPrimitive::kNone;
}

void RecurrenceGuard::progressed() {
  rotation_run_ = MotionPrimitive::kNone;
  count_ = 0;  // the peg went deeper: a new situation, earlier poses are not recurrences
  next_ = 0;
}

void RecurrenceGuard::rotation_check(bool contact, std::int32_t mz_mNm, const ControllerSettings& s) {
  // A rotation after which |Mz| grew by more than rotation_block_mNm did not turn the peg: the
  // servo wound up against a jam. The same rotation is not made again straight away.
  rotation_blocked_ = MotionPrimitive::kNone;
  if (is_rotation(last_motion_) && contact) {
    const std::int32_t before = mz_before_ < 0 ? -mz_before_ : mz_before_;
    const std::int32_t after = mz_mNm < 0 ? -mz_mNm : mz_mNm;
    if (after > before + s.rotation_block_mNm) rotation_blocked_ = last_motion_;
  }
}

bool RecurrenceGuard::visited(MotionPrimitive m, const ControllerSettings& s) const {
  std::int32_t next[4];
  step_pose(m, s, next);
  for (std::size_t i = 0; i < count_; ++i) {
    if (visited_[i][0] == next[0] && visited_[i][1] == next[1] && visited_[i][2] == next[2] &&
        visited_[i][3] == next[3]) {
      return true;
    }
  }
  return false;
}

bool RecurrenceGuard::within_bound(MotionPrimitive c, const ControllerSettings& s) const {
  std::int32_t next[4];
  step_pose(c, s, next);
  return (next[3] < 0 ? -next[3] : next[3]) <= s.max_recovery_rotation_mdeg;
}

MotionPrimitive RecurrenceGuard::avoid(MotionPrimitive m, const NormalisedWrench& pattern, bool absorbed,
                                       const ControllerSettings& s) {
  // A Z- right after one the parts absorbed would only press harder: treated as a recurrence.
  const bool recurring = s.rotate_on_recurrence &&
                         (visited(m, s) || (m == MotionPrimitive::kZMinus && absorbed) || m == rotation_blocked_);
  const int smz = sign_of(pattern, 5, s.rotation_deadband);
  // A rotation jam, once found, is turned out first: while Mz keeps the sign that asked for the
  // rotation, a recalled translation is another step of that rotation (the lateral forces of the
  // jam would only send the peg back and forth again).
  const bool run_on = rotation_run_ != MotionPrimitive::kNone && rotation_run_ != rotation_blocked_ &&
                      !is_rotation(m) && !is_along_z(m) &&
                      smz == (rotation_run_ == MotionPrimitive::kRzPlus ? 1 : -1) && within_bound(rotation_run_, s);
  if (!run_on) rotation_run_ = MotionPrimitive::kNone;
  MotionPrimitive r = m;
  if (run_on) {
    r = rotation_run_;
  } else if (recurring) {
    r = replacement(m, pattern, s);
  }
  remember();
  return r;
}

// The first candidate, best first, that leads to a pose not in the window (m when none does).
MotionPrimitive RecurrenceGuard::replacement(MotionPrimitive m, const NormalisedWrench& pattern, const ControllerSettings& s) {
  const int sx = sign_of(pattern, 0, s.rotation_deadband);
  const int sy = sign_of(pattern, 1, s.rotation_deadband);
  const int smz = sign_of(pattern, 5, s.rotation_deadband);
  const MotionPrimitive lateral = lateral_of(sx, sy);
  MotionPrimitive by_mz = last_rotation_ == MotionPrimitive::kRzPlus ? MotionPrimitive::kRzPlus : MotionPrimitive::kRzMinus;
  if (smz != 0) by_mz = smz > 0 ? MotionPrimitive::kRzPlus : MotionPrimitive::kRzMinus;
  // Candidates, best first: the rotation Mz asks for (the jam the lateral forces hide), the
  // translation along the lateral force, the other rotation, then the translations in the
  // seed's order.
  MotionPrimitive candidates[3 + 8] = {by_mz, lateral, opposite(by_mz),
                                       MotionPrimitive::kXPlus, MotionPrimitive::kXMinus,
                                       MotionPrimitive::kYPlus, MotionPrimitive::kYMinus,
                                       MotionPrimitive::kXPlusYPlus, MotionPrimitive::kXPlusYMinus,
                                       MotionPrimitive::kXMinusYPlus, MotionPrimitive::kXMinusYMinus};
  if (smz == 0 && lateral != MotionPrimitive::kNone) {  // no Mz: the lateral force first
    candidates[0] = lateral;
    candidates[1] = by_mz;
  }
  // The rotation a clear Mz asks for may go back to a remembered pose (it undoes a rotation made
  // against Mz), but not straight back: Mz that flips with every step is no rotation jam.
  const MotionPrimitive asked = smz != 0 && opposite(by_mz) != last_motion_ ? by_mz : MotionPrimitive::kNone;
  MotionPrimitive r = m;
  for (MotionPrimitive c : candidates) {
    if (is_rotation(c) && (!within_bound(c, s) || c == rotation_blocked_)) continue;  // bounded, not into a jam
    if (c != MotionPrimitive::kNone && c != m && (c == asked || !visited(c, s))) {
      r = c;
      break;
    }
  }
  if (r == asked && s.rotation_runs) rotation_run_ = r;
  return r;
}

void RecurrenceGuard::remember() {
  for (int k = 0; k < 4; ++k) visited_[next_][k] = pose_[k];
  next_ = (next_ + 1) % kRecurrenceWindow;
  if (count_ < kRecurrenceWindow) ++count_;
}

void RecurrenceGuard::made(MotionPrimitive m, std::int32_t mz_mNm, const ControllerSettings& s) {
  step_pose(m, s, pose_);
  last_motion_ = m;
  mz_before_ = mz_mNm;
  if (is_rotation(m)) last_rotation_ = m;
}

void RecurrenceGuard::descended(const ControllerSettings& s) {
  remember();  // a contact that sends the peg back up here is a recurrence
  step_pose(MotionPrimitive::kZMinus, s, pose_);
  last_motion_ = MotionPrimitive::kZMinus;
}

void RecurrenceGuard::lifted(std::int32_t lift_um, std::int32_t mz_mNm) {
  remember();
  pose_[2] += lift_um;
  last_motion_ = MotionPrimitive::kZPlus;
  mz_before_ = mz_mNm;
}

// The commanded pose after motion m from pose_ (um, um, um, mdeg).
void RecurrenceGuard::step_pose(MotionPrimitive m, const ControllerSettings& s, std::int32_t out[4]) const {
  const MotionDirection d = motion_direction(m);
  const std::int32_t t = m == MotionPrimitive::kZMinus ? s.insertion_step_um : s.alignment_step_um;
  out[0] = pose_[0] + d.axis[0] * t;
  out[1] = pose_[1] + d.axis[1] * t;
  out[2] = pose_[2] + d.axis[2] * t;
  out[3] = pose_[3] + d.axis[5] * s.alignment_step_mdeg;
}

}  // namespace ftskill::skill
