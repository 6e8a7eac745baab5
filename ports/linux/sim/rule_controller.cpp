// ports/linux/sim/rule_controller.cpp — see rule_controller.hpp.
#include "sim/rule_controller.hpp"

#include <algorithm>
#include <cmath>

namespace ftskill::sim {

EpisodeResult run_rule_episode(Cell& cell, const Offset& offset, const RuleControllerConfig& c) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  EpisodeResult r;
  cell.reset(offset);
  const double t0 = cell.sim_time_s();
  while (r.total_motions < c.max_motions && !cell.inserted()) {
    const Wrench w = cell.contact_wrench();
    const double f = std::sqrt(double(w.fx) * w.fx + double(w.fy) * w.fy + double(w.fz) * w.fz);
    const double m = std::sqrt(double(w.mx) * w.mx + double(w.my) * w.my + double(w.mz) * w.mz);
    r.peak_force_n = std::max(r.peak_force_n, f);
    r.peak_torque_nm = std::max(r.peak_torque_nm, m);
    if (!r.first_contact_seen && f > c.force_threshold_n) {
      r.first_contact_seen = true;
      r.first_contact = w;
    }
    const int sx = std::fabs(w.fx) > c.force_threshold_n ? (w.fx > 0 ? 1 : -1) : 0;
    const int sy = std::fabs(w.fy) > c.force_threshold_n ? (w.fy > 0 ? 1 : -1) : 0;
    const int srz = std::fabs(w.mz) > c.moment_threshold_nm ? (w.mz > 0 ? 1 : -1) : 0;
    if (sx != 0 || sy != 0 || srz != 0) {
      cell.command_increment(sx * c.align_step_mm * 1e-3, sy * c.align_step_mm * 1e-3, 0.0,
                             srz * c.align_step_deg * kDeg);
      ++r.alignment_motions;
    } else {
      cell.command_increment(0.0, 0.0, -c.insert_step_mm * 1e-3, 0.0);
    }
    r.physics_steps += cell.settle().steps;
    ++r.total_motions;
  }
  r.inserted = cell.inserted();
  r.sim_time_s = cell.sim_time_s() - t0;
  return r;
}

}  // namespace ftskill::sim
