#include "skill/pattern_motion_selection.hpp"

#include "skill/primitives.hpp"

namespace ftskill::skill {

SelectionDecision select_pattern_motion(const SelectionInput& in, const ControllerSettings& s) {
  if (in.merit_before_milli >= s.merit_limit_milli || in.merit_after_milli >= s.merit_limit_milli) {
    return {Zone::kErrorRecovery, false};
  }
  // seed 000 Eq. (1): F_after < 0.1 x F_before, as F_after x 1000 < ratio_permille x F_before.
  const std::uint64_t after = static_cast<std::uint64_t>(in.merit_after_milli) * 1000u;
  const std::uint64_t before = static_cast<std::uint64_t>(in.merit_before_milli) * s.learn_ratio_permille;
  if (!(after < before)) return {Zone::kRecall, false};
  // §3.2.1: never learn along the insertion direction, nor from free space, nor below the minimum
  // force value at which on-line learning starts.
  const bool learn = s.online_learning && is_valid_primitive(static_cast<std::uint8_t>(in.motion)) &&
                     !is_along_z(in.motion) && in.merit_before_milli >= s.contact_merit_milli &&
                     in.merit_before_milli >= s.learn_min_merit_milli;
  return {Zone::kLearning, learn};
}

}  // namespace ftskill::skill
