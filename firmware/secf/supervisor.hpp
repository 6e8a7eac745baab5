// firmware/secf/supervisor.hpp — seed 002's supervisory controller (§III, Fig. 1; §IV-C, Fig. 6)
// with its signal-level force limit and force guard, and SkillExecutor, the per-control-period
// chain classifier -> event trigger -> supervisor that a board strategy wraps.
//
// WHAT ONE CONTROL PERIOD DOES (Supervisor::step)
//   1. Force guard: |f| > guard force or |m| > guard moment. The command is zero this period
//      (the guard stops the motion) and the trigger is forced (event_trigger.hpp, force()): the
//      guard triggers the classifier and the supervisor (§III). A guard that lasts guard_hold_ms
//      stops the skill (StopReason::kGuardPersisted).
//   2. At most one event (the trigger's rules). Its SECF:
//        the goal                    -> kGoalReached: zero velocity, the skill is finished;
//        a node of the current path  -> that node's command;
//        a node of another path only -> control switches to that path (§IV-C) and its command;
//        no node (outside the graph) -> the configured reaction (skill_image.hpp): hold, back off
//                                       along the last command, or stop (kOutsideGraph).
//      A later event of an SECF of the graph ends a hold or a back-off.
//   3. Timeouts: hold_ms, back_off_ms, node_timeout_ms (each its own stop reason).
//   4. The command: the node's unit direction x linear speed and unit rotation x angular speed
//      (base frame, um/s and mdeg/s); then the force limit: when |f| > force limit, add
//      gain x (|f| - set value) along the measured force (the environment's push on the part,
//      rotated into the base frame by the tool's orientation), so the part yields until |f| is
//      back near the set value; the correction is capped at twice the linear speed.
//   Before the first event (start in free space) the command is zero.
// INTEGERS: forces mN, moments mN·m, velocities um/s and mdeg/s, directions Q14; |f| by an
//   integer square root. No division but one per axis for the force's unit vector.
// COST: step() O(1) + O(N) node look-up on an event (N <= 32); a few hundred instructions.
//   SkillExecutor::step adds the classifier's O(categories x 12) (docs/secf.md, "Cost").
// No heap; one task; not reentrant.
#pragma once

#include <cstdint>

#include "core/percept.hpp"
#include "core/strategy.hpp"
#include "secf/event_trigger.hpp"
#include "secf/secf_classifier.hpp"
#include "secf/skill_image.hpp"

namespace ftskill::secf {

enum class SupervisorPhase : std::uint8_t {
  kIdle = 0,         // no skill running
  kWaitingFirst,     // started, no event yet: zero command
  kMoving,           // executing a node's command
  kHolding,          // outside the graph, reaction hold
  kBackingOff,       // outside the graph, reaction back-off
  kGoalReached,      // the goal SECF was an event: finished
  kStopped,          // stopped for stop_reason()
};
const char* to_string(SupervisorPhase p);

enum class StopReason : std::uint8_t {
  kNone = 0,
  kOperator,          // stop() from outside
  kOutsideGraph,      // an SECF not in the graph, reaction stop
  kHoldTimeout,       // held hold_ms outside the graph
  kBackOffExhausted,  // backed off back_off_ms without meeting the graph again
  kGuardPersisted,    // the force guard lasted guard_hold_ms
  kNodeTimeout,       // node_timeout_ms in one node without an event
  kSensor,            // a sample the pipeline flagged
};
const char* to_string(StopReason r);

// What one control period asks for.
struct SupervisorOutput {
  VelocityReference velocity;   // base frame; zero unless moving, holding with a correction, backing off
  TriggerEvent event;           // the period's event, if any
  bool guard = false;           // the force guard held the motion this period
  bool limited = false;         // the force limit corrected the command this period
  bool path_switched = false;   // the event moved control to another path
  SupervisorPhase phase = SupervisorPhase::kIdle;
  StopReason stop = StopReason::kNone;  // set in the period the skill stops
};

struct SupervisorCounters {
  std::uint32_t events = 0;
  std::uint32_t path_switches = 0;
  std::uint32_t outside_graph = 0;     // events of an SECF not in the graph
  std::uint32_t guard_periods = 0;
  std::uint32_t limited_periods = 0;
  std::uint8_t last_outside = kUnclassified;  // the last SECF met outside the graph
};

class Supervisor {
 public:
  // Binds to a checked graph and settings (skill_image.hpp, check_graph / decode_skill); both must
  // outlive the supervisor and not change while it runs.
  Supervisor(const SkillGraph& graph, const SkillSettings& settings);

  // Starts on path 0 from "no event yet". The trigger is reset. O(1).
  void start(std::uint64_t now_us);
  // Stop from outside (default: the operator): kStopped with r, unless idle or stopped. O(1).
  void stop(StopReason r = StopReason::kOperator);
  // Back to idle (a new skill is being loaded). O(1).
  void idle();
  // The tool's orientation in the base frame (rows: base axes; Q14), for the force limit; identity
  // until set. O(1).
  void set_tool_rotation(const std::int16_t r_q14[3][3]);

  // One control period (WHAT ONE CONTROL PERIOD DOES). classified: the classifier's answer (an
  // SECF or kUnclassified); force and moment of the sample in the tool frame. O(1) + O(N) on an event.
  SupervisorOutput step(std::uint64_t now_us, std::uint8_t classified, const std::int32_t force_mN[3],
                        const std::int32_t moment_mNm[3]);

  SupervisorPhase phase() const { return phase_; }
  StopReason stop_reason() const { return stop_reason_; }
  std::uint8_t current_path() const { return path_; }
  std::uint8_t current_node() const { return node_; }  // kNoNode before the first node
  std::uint8_t current_secf() const { return trigger_.current(); }
  const SupervisorCounters& counters() const { return counters_; }

 private:
  void on_event(const TriggerEvent& e, SupervisorOutput& out);
  void halt(StopReason r, SupervisorOutput& out);
  VelocityReference node_command() const;
  bool add_force_limit(const std::int32_t force_mN[3], std::uint32_t fmag, VelocityReference& v) const;

  const SkillGraph& graph_;
  const SkillSettings& settings_;
  EventTrigger trigger_;
  std::int16_t rotation_[3][3] = {{kQ14One, 0, 0}, {0, kQ14One, 0}, {0, 0, kQ14One}};
  SupervisorPhase phase_ = SupervisorPhase::kIdle;
  StopReason stop_reason_ = StopReason::kNone;
  std::uint8_t path_ = 0;
  std::uint8_t node_ = kNoNode;
  std::uint64_t phase_since_us_ = 0;  // start of the node, hold or back-off
  bool guarded_ = false;
  std::uint64_t guard_since_us_ = 0;
  VelocityReference last_command_{};  // the last node command (for back-off)
  SupervisorCounters counters_{};
};

// The chain a strategy runs each control period: classify the percept, then Supervisor::step.
// Owns the classifier, the graph and the settings (loaded from a skill image). Memory: the
// classifier (about 4.8 KiB) + graph (520 B) + a few dozen bytes.
class SkillExecutor {
 public:
  SkillExecutor() : supervisor_(graph_, settings_) {}

  // Loads a skill image for the board's grasp (skill_image.hpp, decode_skill): all or nothing, the
  // refusal names its reason. The supervisor is left idle (a running skill stops). O(size).
  SkillRefusal load(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp);
  bool loaded() const { return loaded_; }

  // kRefused without a loaded skill. O(1).
  [[nodiscard]] Status start(std::uint64_t now_us);
  void stop() { supervisor_.stop(); }

  // One control period. A flagged sample (sensor_ok false) stops the skill (kSensor) before
  // anything else. O(categories x 12) + Supervisor::step.
  SupervisorOutput step(const Percept& p);

  const Supervisor& supervisor() const { return supervisor_; }
  Supervisor& supervisor() { return supervisor_; }
  const SecfClassifier& classifier() const { return classifier_; }
  const SkillGraph& graph() const { return graph_; }
  const SkillSettings& settings() const { return settings_; }
  const Grasp& grasp() const { return grasp_; }
  std::uint8_t last_classified() const { return last_classified_; }

 private:
  SecfClassifier classifier_;
  SkillGraph graph_{};
  SkillSettings settings_{};
  Grasp grasp_{};
  Supervisor supervisor_;
  bool loaded_ = false;
  std::uint8_t last_classified_ = kUnclassified;
};

}  // namespace ftskill::secf
