// tests/firmware/skill/fake_cell.hpp — a scripted robot and peg-in-hole cell for the controller tests.
//
// The robot executes each FT_MOTION action after ack_delay_us and acknowledges it; the cell turns
// the peg pose into a wrench with a simple compliant-contact model:
//   - the hole is centred at x = y = 0 with clearance_um radial play (per axis) and rotational play
//     clearance_mdeg about Z; its bottom is at z = -hole_depth_um;
//   - outside the play, below z = 0 the peg presses on the chamfer/top face: fz = k_z x penetration,
//     and the chamfer pushes it towards the centre: fx = -k_lat x sign(x) x penetration (the same for
//     y), mz = -k_rot x sign(rz) x penetration;
//   - inside the play, the peg slides down freely until the hole bottom, where fz = k_z x depth;
//   - a surface_present = false cell is free space everywhere.
// Percepts are normalised against full scales (40 N, 2 N·m) and carry the merit figure of seed 000
// Eq. (2) with S = 100 in N and N·m, computed in double here (independent of the firmware).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "skill/controller.hpp"

namespace ftskill::test {

struct CellModel {
  double x_um = 0, y_um = 0, z_um = 500, rz_mdeg = 0;
  double clearance_um = 50, clearance_mdeg = 300;
  double hole_depth_um = 1e9;
  bool surface_present = true;
  double k_z_N_per_um = 0.02;      // 20 N/mm
  double k_lat_N_per_um = 0.01;    // lateral chamfer reaction
  double k_rot_Nm_per_um = 0.0005; // moment about Z from an Rz misalignment
  double extra_fz_N = 0;           // scripted disturbance

  void wrench(double f[3], double m[3]) const {
    f[0] = f[1] = f[2] = m[0] = m[1] = m[2] = 0;
    if (!surface_present) return;
    const bool in_x = std::fabs(x_um) <= clearance_um;
    const bool in_y = std::fabs(y_um) <= clearance_um;
    const bool in_rz = std::fabs(rz_mdeg) <= clearance_mdeg;
    if (in_x && in_y && in_rz) {
      if (z_um < -hole_depth_um) f[2] = k_z_N_per_um * (-hole_depth_um - z_um);
    } else if (z_um < 0) {
      const double pen = -z_um;
      f[2] = k_z_N_per_um * pen;
      if (!in_x) f[0] = -k_lat_N_per_um * pen * (x_um > 0 ? 1 : -1);
      if (!in_y) f[1] = -k_lat_N_per_um * pen * (y_um > 0 ? 1 : -1);
      if (!in_rz) m[2] = -k_rot_Nm_per_um * pen * (rz_mdeg > 0 ? 1 : -1);
    }
    f[2] += extra_fz_N;
  }

  void apply(ftskill::MotionPrimitive m, double amount) {
    const ftskill::MotionDirection d = ftskill::motion_direction(m);
    x_um += d.axis[0] * amount;
    y_um += d.axis[1] * amount;
    z_um += d.axis[2] * amount;
    rz_mdeg += d.axis[5] * amount;
  }
};

inline ftskill::Unorm normalise(double v, double full_scale) {
  return ftskill::unorm_from_float(static_cast<float>(0.5 + 0.5 * v / full_scale));
}

inline Percept percept_of(const CellModel& cell, std::uint64_t t_us) {
  double f[3], m[3];
  cell.wrench(f, m);
  Percept p;
  p.time_us = t_us;
  for (int i = 0; i < 3; ++i) {
    p.pattern.v[i] = normalise(f[i], 40.0);
    p.pattern.v[3 + i] = normalise(m[i], 2.0);
    p.force_mN[i] = static_cast<std::int32_t>(std::lround(f[i] * 1000));
    p.moment_mNm[i] = static_cast<std::int32_t>(std::lround(m[i] * 1000));
  }
  const double merit = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + 100 * (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]));
  p.merit_milli = static_cast<std::uint32_t>(std::lround(merit * 1000));
  return p;
}

// Nearest-neighbour stand-in for the Fuzzy ARTMAP: learns pairs, predicts the motion of the nearest
// stored pattern (L1), kNone when empty or the nearest is farther than radius.
struct TableNetwork final : skill::Network {
  struct Pair {
    NormalisedWrench p;
    ftskill::MotionPrimitive m;
  };
  std::vector<Pair> pairs;
  std::size_t capacity = 1000;
  unsigned radius = 65536 * 6;
  int learn_calls = 0;

  ftskill::MotionPrimitive predict(const NormalisedWrench& p) override {
    ftskill::MotionPrimitive best = ftskill::MotionPrimitive::kNone;
    unsigned best_d = radius + 1;
    for (const Pair& q : pairs) {
      unsigned d = 0;
      for (int i = 0; i < 6; ++i) d += static_cast<unsigned>(std::abs(int(p.v[i]) - int(q.p.v[i])));
      if (d < best_d) {
        best_d = d;
        best = q.m;
      }
    }
    return best;
  }
  ftskill::Status learn(const NormalisedWrench& p, ftskill::MotionPrimitive m) override {
    ++learn_calls;
    if (pairs.size() >= capacity) return ftskill::Status::kFull;
    pairs.push_back({p, m});
    return ftskill::Status::kOk;
  }
};

// Sign rules standing in for the fuzzy classifier: the axis the pattern deviates most on names the
// correction (fx pos -> X+, mz pos -> Rz+, only fz pos -> Z+, nothing -> Z-).
struct SignRules final : skill::RuleBook {
  bool chamfered_answer = true;
  bool silent = false;
  int chamfer_calls = 0;
  ftskill::MotionPrimitive classify(const NormalisedWrench& p, bool) override {
    if (silent) return ftskill::MotionPrimitive::kNone;
    auto sign = [&](int i) { return p.v[i] > 16600 ? 1 : (p.v[i] < 16168 ? -1 : 0); };
    const int sx = sign(0), sy = sign(1), sz = sign(2), smz = sign(5);
    using M = ftskill::MotionPrimitive;
    if (smz > 0) return M::kRzPlus;
    if (smz < 0) return M::kRzMinus;
    if (sx > 0 && sy > 0) return M::kXPlusYPlus;
    if (sx > 0 && sy < 0) return M::kXPlusYMinus;
    if (sx < 0 && sy > 0) return M::kXMinusYPlus;
    if (sx < 0 && sy < 0) return M::kXMinusYMinus;
    if (sx > 0) return M::kXPlus;
    if (sx < 0) return M::kXMinus;
    if (sy > 0) return M::kYPlus;
    if (sy < 0) return M::kYMinus;
    if (sz > 0) return M::kZPlus;
    return M::kZMinus;
  }
  bool chamfered(const NormalisedWrench&) override {
    ++chamfer_calls;
    return chamfered_answer;
  }
};

// Also a KnowledgeSource of what it stored, for pre-training.
struct VectorSink final : skill::KnowledgeSink, skill::KnowledgeSource {
  struct Entry {
    NormalisedWrench p;
    ftskill::MotionPrimitive m;
    skill::KnowledgeOrigin origin;
  };
  std::vector<Entry> entries;
  std::size_t capacity = 1000;
  ftskill::Status store(const NormalisedWrench& p, ftskill::MotionPrimitive m, skill::KnowledgeOrigin o) override {
    if (entries.size() >= capacity) return ftskill::Status::kFull;
    entries.push_back({p, m, o});
    return ftskill::Status::kOk;
  }
  bool pair(std::size_t i, NormalisedWrench& p, ftskill::MotionPrimitive& m) override {
    if (i >= entries.size()) return false;
    p = entries[i].p;
    m = entries[i].m;
    return true;
  }
};

// The robot side: executes motions after a delay and acknowledges them; records every action.
struct FakeRobot {
  CellModel cell;
  std::uint32_t ack_delay_us = 3000;
  bool acknowledge = true;
  bool refuse = false;
  std::vector<skill::Action> actions;
  bool pending = false;
  skill::Action in_flight;
  std::uint64_t due_us = 0;
  std::size_t max_actions_per_call = 0;
  bool veto_learning = false;  // every percept arrives with a monitor's learning veto

  void take(skill::NeuralNetworkController& c, std::uint64_t now_us) {
    skill::Action a;
    std::size_t n = 0;
    while (c.take_action(a)) {
      ++n;
      actions.push_back(a);
      if (a.kind == skill::ActionKind::kMotion) {
        pending = true;
        in_flight = a;
        due_us = now_us + ack_delay_us;
      } else if (a.kind == skill::ActionKind::kStop) {
        pending = false;  // the robot halts: the motion is not completed
      }
    }
    if (n > max_actions_per_call) max_actions_per_call = n;  // the header promises <= 3
  }

  // Run the loop at 1 kHz until `until_us` or the predicate holds.
  std::uint64_t run(skill::NeuralNetworkController& c, std::uint64_t from_us, std::uint64_t until_us,
                    const std::function<bool()>& stop_when = nullptr) {
    std::uint64_t t = from_us;
    for (; t < until_us; t += 1000) {
      if (pending && acknowledge && t >= due_us) {
        pending = false;
        if (!refuse) cell.apply(in_flight.primitive, in_flight.amount);
        c.on_motion_ack(!refuse, t);
        take(c, t);
      }
      Percept p = percept_of(cell, t);
      p.learning_vetoed = veto_learning;
      c.on_percept(p);
      take(c, t);
      if (stop_when && stop_when()) return t + 1000;
    }
    return t;
  }

  std::size_t count(skill::ActionKind k) const {
    std::size_t n = 0;
    for (const auto& a : actions) n += a.kind == k ? 1 : 0;
    return n;
  }
  std::size_t count_motions(skill::MotionPurpose p) const {
    std::size_t n = 0;
    for (const auto& a : actions) n += (a.kind == skill::ActionKind::kMotion && a.purpose == p) ? 1 : 0;
    return n;
  }
};

}  // namespace ftskill::test
