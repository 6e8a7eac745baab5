// ports/linux/sim/rule_controller.hpp — the naive rule controller that validates the physics
// without the firmware (docs/experiments.md, "Physics validation (no firmware)"): each motion is
//   - 0.1 mm towards the lateral force when |fx| or |fy| exceeds the force threshold
//     (both axes: a diagonal), and/or
//   - 0.1 degree following mz when |mz| exceeds the moment threshold,
//   - otherwise 0.3 mm down (-Z).
// It is not the skill: it knows the seed's sign conventions by construction and has no learning.
// Host only; the reference a physics change must keep passing (tests/ports/linux_sim).
#pragma once

#include "sim/cell.hpp"

namespace ftskill::sim {

struct RuleControllerConfig {
  double force_threshold_n = 1.0;
  double moment_threshold_nm = 0.01;
  double align_step_mm = 0.1;
  double align_step_deg = 0.1;
  double insert_step_mm = 0.3;
  int max_motions = 600;
};

struct EpisodeResult {
  bool inserted = false;
  int total_motions = 0;
  int alignment_motions = 0;
  long long physics_steps = 0;
  double peak_force_n = 0;
  double peak_torque_nm = 0;
  double sim_time_s = 0;
  bool first_contact_seen = false;
  Wrench first_contact{};  // the first settled wrench with |f| > the force threshold
};

// Runs one episode from reset(offset) to three-quarter depth or max_motions.
EpisodeResult run_rule_episode(Cell& cell, const Offset& offset, const RuleControllerConfig& config = {});

}  // namespace ftskill::sim
