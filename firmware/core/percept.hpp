// firmware/core/percept.hpp — one filtered F/T sample as every strategy and monitor sees it
// (core/strategy.hpp, core/monitor.hpp).
//
// Units of the board's decisions: forces in mN, moments in mN·m, the merit figure
// F of seed 000 Eq. (2) in milli-units (F x 1000, with S = 100 when forces are in N and moments in
// N·m, which equals the seed's S = 1 with moments in N·dm), translations in micrometres, rotations
// in millidegrees. Integers only, so the host and the board decide identically on identical
// inputs. docs/conventions.md ("Units", "Normalised wrench", "Merit figure") gives the reasons.
#pragma once

#include <cstdint>

#include "core/normalised_wrench.hpp"

namespace ftskill {

// One filtered F/T sample.
struct Percept {
  std::uint64_t time_us = 0;            // monotonic time of the sample
  NormalisedWrench pattern;             // the sample's normalised wrench (core/normalised_wrench.hpp)
  std::uint32_t merit_milli = 0;        // seed 000 Eq. (2) x 1000
  std::int32_t force_mN[3] = {0, 0, 0};
  std::int32_t moment_mNm[3] = {0, 0, 0};
  bool sensor_ok = true;                // false: the F/T pipeline flagged this sample (fault, overload)
  // A monitor vetoed learning from this sample (Monitor::on_sample): a strategy that learns on line
  // learns nothing from a measurement that includes it. Set by the application, never by the pipeline.
  bool learning_vetoed = false;
};

}  // namespace ftskill
