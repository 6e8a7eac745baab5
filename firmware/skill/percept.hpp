// firmware/skill/percept.hpp — what the controller sees of one filtered F/T sample.
//
// Units of the whole controller (firmware/skill): forces in mN, moments in mN·m, the merit figure
// F of seed 000 Eq. (2) in milli-units (F x 1000, with S = 100 when forces are in N and moments in
// N·m, which equals the seed's S = 1 with moments in N·dm), translations in micrometres, rotations
// in millidegrees. Integers only, so the host and the board decide identically on identical
// inputs. docs/conventions.md ("Units", "Normalised wrench", "Merit figure") gives the reasons.
#pragma once

#include <cstdint>

#include "core/normalised_wrench.hpp"

namespace ftskill::skill {

// One filtered F/T sample as the controller sees it.
struct Percept {
  std::uint64_t time_us = 0;            // monotonic time of the sample
  NormalisedWrench pattern;             // the sample's normalised wrench (core/normalised_wrench.hpp)
  std::uint32_t merit_milli = 0;        // seed 000 Eq. (2) x 1000
  std::int32_t force_mN[3] = {0, 0, 0};
  std::int32_t moment_mNm[3] = {0, 0, 0};
  bool sensor_ok = true;                // false: the F/T pipeline flagged this sample (fault, overload)
};

}  // namespace ftskill::skill
