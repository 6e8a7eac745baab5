#include "skill/rim_search.hpp"

#include "skill/primitives.hpp"

namespace ftskill::skill {

namespace {

// Mx or My (component i) within the overhang band around 0.5.
bool level(const NormalisedWrench& p, int i, Unorm overhang) {
  const std::int32_t v = static_cast<std::int32_t>(p.v[i]) - static_cast<std::int32_t>(kUnormHalf);
  return (v < 0 ? -v : v) <= static_cast<std::int32_t>(overhang);
}

}  // namespace

// One more step in dir stays within the span of the search and the bound of the insertion.
bool RimSearch::room(MotionPrimitive dir, std::int32_t rz_mdeg, const ControllerSettings& s) const {
  const std::int32_t next = rz_mdeg + (dir == MotionPrimitive::kRzPlus ? 1 : -1) * s.alignment_step_mdeg;
  const std::int32_t from_origin = next - origin_mdeg_;
  const std::int32_t from_start = next < 0 ? -next : next;
  return (from_origin < 0 ? -from_origin : from_origin) <= s.rim_search_span_mdeg &&
         from_start <= s.max_recovery_rotation_mdeg;
}

MotionPrimitive RimSearch::next(const Measurement& m, bool chamferless, bool absorbed, std::int32_t rz_mdeg,
                                MotionPrimitive last_rotation, const ControllerSettings& s) {
  if (!s.rim_search || !chamferless) {
    active_ = false;
    return MotionPrimitive::kNone;
  }
  if (absorbed) {
    if (!active_) {
      active_ = true;
      reversed_ = false;
      origin_mdeg_ = rz_mdeg;
      dir_ = last_rotation == MotionPrimitive::kRzPlus ? MotionPrimitive::kRzPlus : MotionPrimitive::kRzMinus;
    }
    merit_milli_ = m.merit_milli;
  }
  if (!active_) return MotionPrimitive::kNone;
  if (static_cast<std::uint64_t>(m.merit_milli) + s.rim_release_milli < merit_milli_) {
    active_ = false;  // the press let go: the peg started into the hole
    return MotionPrimitive::kNone;
  }
  if (!level(m.pattern, 3, s.rim_overhang) || !level(m.pattern, 4, s.rim_overhang)) {
    return MotionPrimitive::kNone;  // it overhangs: translate first
  }
  if (!room(dir_, rz_mdeg, s)) {
    if (reversed_) {
      active_ = false;  // both sweeps made: the network decides again
      return MotionPrimitive::kNone;
    }
    reversed_ = true;
    dir_ = opposite(dir_);
    if (!room(dir_, rz_mdeg, s)) {
      active_ = false;
      return MotionPrimitive::kNone;
    }
  }
  return dir_;
}

}  // namespace ftskill::skill
