// firmware/secf/supervisor.cpp — the supervisory state machine with force limit and force guard,
// and the executor chain; the rules are in supervisor.hpp.
#include "secf/supervisor.hpp"

#include "secf/integer_sqrt.hpp"

namespace ftskill::secf {

namespace {

std::uint32_t magnitude(const std::int32_t v[3]) {
  std::uint64_t s = 0;
  for (int i = 0; i < 3; ++i) s += static_cast<std::uint64_t>(static_cast<std::int64_t>(v[i]) * v[i]);
  return integer_sqrt(s);
}

std::int32_t scale_q14(std::int32_t q14, std::uint32_t speed) {
  return static_cast<std::int32_t>((static_cast<std::int64_t>(q14) * speed) / kQ14One);
}

}  // namespace

const char* to_string(SupervisorPhase p) {
  switch (p) {
    case SupervisorPhase::kIdle: return "idle";
    case SupervisorPhase::kWaitingFirst: return "waiting-first-secf";
    case SupervisorPhase::kMoving: return "moving";
    case SupervisorPhase::kHolding: return "holding";
    case SupervisorPhase::kBackingOff: return "backing-off";
    case SupervisorPhase::kGoalReached: return "goal-reached";
    case SupervisorPhase::kStopped: return "stopped";
  }
  return "invalid";
}

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kOperator: return "operator";
    case StopReason::kOutsideGraph: return "outside-graph";
    case StopReason::kHoldTimeout: return "hold-timeout";
    case StopReason::kBackOffExhausted: return "back-off-exhausted";
    case StopReason::kGuardPersisted: return "guard-persisted";
    case StopReason::kNodeTimeout: return "node-timeout";
    case StopReason::kSensor: return "sensor";
  }
  return "invalid";
}

Supervisor::Supervisor(const SkillGraph& graph, const SkillSettings& settings) : graph_(graph), settings_(settings) {}

void Supervisor::start(std::uint64_t now_us) {
  trigger_.reset();
  trigger_.set_persistence(static_cast<std::uint32_t>(settings_.persist_ms) * 1000u);
  phase_ = SupervisorPhase::kWaitingFirst;
  stop_reason_ = StopReason::kNone;
  path_ = 0;
  node_ = kNoNode;
  phase_since_us_ = now_us;
  guarded_ = false;
  last_command_ = VelocityReference{};
  counters_ = SupervisorCounters{};
}

void Supervisor::stop(StopReason r) {
  if (phase_ == SupervisorPhase::kIdle || phase_ == SupervisorPhase::kStopped) return;
  phase_ = SupervisorPhase::kStopped;
  stop_reason_ = r;
}

void Supervisor::idle() {
  phase_ = SupervisorPhase::kIdle;
  stop_reason_ = StopReason::kNone;
  node_ = kNoNode;
}

void Supervisor::set_tool_rotation(const std::int16_t r_q14[3][3]) {
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) rotation_[i][k] = r_q14[i][k];
  }
}

void Supervisor::halt(StopReason r, SupervisorOutput& out) {
  phase_ = SupervisorPhase::kStopped;
  stop_reason_ = r;
  out.stop = r;
  out.velocity = VelocityReference{};
}

VelocityReference Supervisor::node_command() const {
  VelocityReference v;
  if (node_ == kNoNode) return v;
  const SkillNode& n = graph_.nodes[node_];
  for (int i = 0; i < 3; ++i) {
    v.linear_um_s[i] = scale_q14(n.direction[i], settings_.linear_speed_um_s);
    v.angular_mdeg_s[i] = scale_q14(n.rotation[i], settings_.angular_speed_mdeg_s);
  }
  return v;
}

void Supervisor::on_event(const TriggerEvent& e, SupervisorOutput& out) {
  ++counters_.events;
  if (e.secf == graph_.goal) {
    phase_ = SupervisorPhase::kGoalReached;
    node_ = kNoNode;
    return;
  }
  const std::uint8_t n = graph_.find_node(e.secf, path_);
  if (n == kNoNode) {
    ++counters_.outside_graph;
    counters_.last_outside = e.secf;
    switch (settings_.reaction) {
      case OutsideGraphReaction::kHold: phase_ = SupervisorPhase::kHolding; break;
      case OutsideGraphReaction::kBackOff: phase_ = SupervisorPhase::kBackingOff; break;
      case OutsideGraphReaction::kStop: halt(StopReason::kOutsideGraph, out); return;
    }
    phase_since_us_ = e.time_us;
    return;
  }
  if (graph_.nodes[n].path != path_) {
    path_ = graph_.nodes[n].path;
    ++counters_.path_switches;
    out.path_switched = true;
  }
  node_ = n;
  phase_ = SupervisorPhase::kMoving;
  phase_since_us_ = e.time_us;
}

bool Supervisor::add_force_limit(const std::int32_t force_mN[3], std::uint32_t fmag, VelocityReference& v) const {
  if (fmag <= settings_.force_limit_mN) return false;
  // The force in the base frame, then its unit vector in Q14 (one 32-bit division an axis).
  std::int32_t fb[3];
  for (int i = 0; i < 3; ++i) {
    std::int64_t s = 0;
    for (int k = 0; k < 3; ++k) s += static_cast<std::int64_t>(rotation_[i][k]) * force_mN[k];
    fb[i] = static_cast<std::int32_t>(s / kQ14One);
  }
  std::uint32_t over = fmag - settings_.force_set_mN;
  std::int64_t corr = static_cast<std::int64_t>(settings_.limit_gain_um_s_per_N) * over / 1000;
  const std::int64_t cap = 2 * static_cast<std::int64_t>(settings_.linear_speed_um_s);
  if (corr > cap) corr = cap;
  std::uint32_t shift = 0;
  while ((fmag >> shift) > 65535u) ++shift;
  const std::int32_t m = static_cast<std::int32_t>(fmag >> shift);
  if (m == 0) return false;
  for (int i = 0; i < 3; ++i) {
    const std::int32_t unit = static_cast<std::int32_t>((fb[i] >> shift) * static_cast<std::int32_t>(kQ14One) / m);
    v.linear_um_s[i] += static_cast<std::int32_t>(corr * unit / kQ14One);
  }
  return true;
}

SupervisorOutput Supervisor::step(std::uint64_t now_us, std::uint8_t classified, const std::int32_t force_mN[3],
                                  const std::int32_t moment_mNm[3]) {
  SupervisorOutput out;
  if (phase_ == SupervisorPhase::kIdle || phase_ == SupervisorPhase::kGoalReached ||
      phase_ == SupervisorPhase::kStopped) {
    out.phase = phase_;
    return out;
  }
  const std::uint32_t fmag = magnitude(force_mN);
  const std::uint32_t mmag = magnitude(moment_mNm);
  const bool guard = fmag > settings_.guard_force_mN || mmag > settings_.guard_moment_mNm;
  TriggerEvent e = trigger_.update(now_us, classified);
  if (!e.fired && guard) e = trigger_.force(now_us);
  out.event = e;
  if (e.fired) on_event(e, out);
  if (phase_ == SupervisorPhase::kStopped || phase_ == SupervisorPhase::kGoalReached) {
    out.phase = phase_;
    return out;
  }
  if (guard) {
    ++counters_.guard_periods;
    if (!guarded_) {
      guarded_ = true;
      guard_since_us_ = now_us;
    }
    out.guard = true;
    if (now_us - guard_since_us_ >= static_cast<std::uint64_t>(settings_.guard_hold_ms) * 1000u) {
      halt(StopReason::kGuardPersisted, out);
    }
    out.phase = phase_;
    return out;  // the guard stops the motion: zero command
  }
  guarded_ = false;
  const std::uint64_t in_phase = now_us - phase_since_us_;
  switch (phase_) {
    case SupervisorPhase::kMoving:
      if (in_phase >= static_cast<std::uint64_t>(settings_.node_timeout_ms) * 1000u) {
        halt(StopReason::kNodeTimeout, out);
        break;
      }
      out.velocity = node_command();
      last_command_ = out.velocity;
      break;
    case SupervisorPhase::kHolding:
      if (in_phase >= static_cast<std::uint64_t>(settings_.hold_ms) * 1000u) halt(StopReason::kHoldTimeout, out);
      break;
    case SupervisorPhase::kBackingOff:
      if (in_phase >= static_cast<std::uint64_t>(settings_.back_off_ms) * 1000u) {
        halt(StopReason::kBackOffExhausted, out);
        break;
      }
      for (int i = 0; i < 3; ++i) {
        out.velocity.linear_um_s[i] = -last_command_.linear_um_s[i] * settings_.back_off_percent / 100;
        out.velocity.angular_mdeg_s[i] = -last_command_.angular_mdeg_s[i] * settings_.back_off_percent / 100;
      }
      break;
    default: break;
  }
  if (phase_ != SupervisorPhase::kStopped && add_force_limit(force_mN, fmag, out.velocity)) {
    out.limited = true;
    ++counters_.limited_periods;
  }
  out.phase = phase_;
  return out;
}

SkillRefusal SkillExecutor::load(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp) {
  supervisor_.idle();
  const SkillRefusal r = decode_skill(data, len, board_grasp, graph_, settings_, grasp_, classifier_);
  if (r == SkillRefusal::kNone) loaded_ = true;
  return r;
}

Status SkillExecutor::start(std::uint64_t now_us) {
  if (!loaded_) return Status::kRefused;
  supervisor_.start(now_us);
  return Status::kOk;
}

SupervisorOutput SkillExecutor::step(const Percept& p) {
  if (!p.sensor_ok) {
    SupervisorOutput out;
    const bool running = supervisor_.phase() != SupervisorPhase::kIdle && supervisor_.phase() != SupervisorPhase::kStopped;
    supervisor_.stop(StopReason::kSensor);
    out.phase = supervisor_.phase();
    if (running) out.stop = StopReason::kSensor;
    return out;
  }
  const Classification c = classifier_.classify(p);
  last_classified_ = c.secf;
  return supervisor_.step(p.time_us, c.secf, p.force_mN, p.moment_mNm);
}

}  // namespace ftskill::secf
