// firmware/skill/controller.hpp — the neural network controller (NNC) of seed 000 (§3, Fig. 1 and
// Fig. 3) with the ACQ-PKB knowledge-base acquisition (§4.2.2), as one bounded state machine
// composed of small parts.
//
// What it does
//   Insertion (Fig. 3): in free space it descends in Z- steps; at contact it recalls the corrective
//   motion for the settled F/T pattern from the network (Fuzzy ARTMAP in the application), asks the
//   robot to make it, measures the pattern again and lets Pattern-Motion Selection decide whether the
//   pair is learned on line (seed 000 Eq. 1, merit figure Eq. 2). Three zones (Fig. 2): learning
//   (F_after < 0.1 F_before), recall only (otherwise, F < F_limit), error recovery (F >= F_limit:
//   stop, fault, wait for a reposition command). The insertion ends after end_z_minus_motions Z-
//   motions that moved the peg (end_condition.hpp); a motion back to a recently commanded pose is
//   replaced (recurrence_guard.hpp); a chamferless peg pressed flat on the rim is turned
//   (rim_search.hpp). Each learned pair is also handed to the knowledge sink: the Enhanced
//   Knowledge Base (EKB) grows from the primitive one.
//   Acquisition (§4.2.2, knowledge_acquisition.hpp): from the insertion centre, for each of the
//   twelve primitives: offset, descend until the contact presses with record_merit (or a percept
//   reaches the force guard), record the settled pattern, let the fuzzy rules name the motion,
//   store the pair, retreat, return. The first contact decides chamfered or chamferless rules.
//   Bounded: each descent has a step limit, each motion an acknowledgement timeout, the whole
//   routine a time limit; any of them, or a force limit, aborts with a fault.
//
// The parts (each a value type with its own header and tests): MeasurementWindow (settle and
// average), EndCondition, RecurrenceGuard, RimSearch, KnowledgeAcquisition, Outbox; the pure
// functions select_pattern_motion() and the primitive helpers. The controller owns the mode, the
// motion in flight, the correction under evaluation and the status, and calls the seams.
//
// Integration (thread model: one caller, the application's control task)
//   - Construct with the settings and three seams (seams.hpp: Network, RuleBook, KnowledgeSink,
//     small abstract classes the composition implements); the controller keeps pointers to them,
//     so they must outlive it.
//   - Feed every filtered F/T sample to on_percept() (1 kHz in the application).
//   - Feed robot events: on_motion_ack(), and the commands start_insertion(), start_acquisition(),
//     reposition_done(), stop(), clear_fault(); and faults detected elsewhere (sensor, lost robot
//     heartbeat, link, contract) to on_fault().
//   - After every call drain take_action() until it returns false and turn each Action into a CAN
//     frame (FT_MOTION, FT_STOP, FT_FAULT) or a bookkeeping step (save after learning). A call
//     queues at most three actions; the outbox holds kOutboxCapacity, so draining after every call
//     never overflows (an undrained outbox is a contract violation, not a silent loss).
//
// Safety (docs/conventions.md, "Safety and the one safe-state path"; docs/controller.md, "Safety"):
// every percept is checked, in every mode, before anything
// else: |f| or |m| over its limit, the merit figure at or over F_limit, or a sample the pipeline
// marked bad stops motion output (a kStop action, then no motion until the operator repositions or
// clears) and raises a kFault action with the code. A measurement window that saw such a sample is
// discarded: nothing is learned from it. Faults are latched; one fault action per cause.
//
// Units (core/percept.hpp): forces in mN, moments in mN·m, merit figure F (Eq. 2, S = 100 in N and N·m)
// in milli-units (F x 1000), translations in micrometres, rotations in millidegrees. Integers only,
// so the host and the board decide identically on identical inputs.
//
// Cost: on_percept() is O(1) integer work plus at most one Network::predict, one Network::learn,
// one RuleBook call, one KnowledgeSink::store and one recurrence check (at most 11 candidate
// motions x kRecurrenceWindow remembered poses). No allocation; the object is ~0.8 KiB (760 bytes on
// the board).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "core/unorm.hpp"
#include "platform/status.hpp"
#include "skill/action.hpp"
#include "skill/end_condition.hpp"
#include "skill/knowledge_acquisition.hpp"
#include "skill/measurement_window.hpp"
#include "skill/outbox.hpp"
#include "skill/pattern_motion_selection.hpp"
#include "core/percept.hpp"
#include "skill/pretrain.hpp"
#include "skill/primitives.hpp"
#include "skill/recurrence_guard.hpp"
#include "skill/rim_search.hpp"
#include "skill/seams.hpp"
#include "skill/settings.hpp"

namespace ftskill::skill {

// How the rule set (chamfered / chamferless) of an insertion is chosen; ROBOT_COMMAND insert option.
enum class RuleChoice : std::uint8_t { kDetect = 0, kChamfered = 1, kChamferless = 2 };
struct InsertionRequest {
  RuleChoice rules = RuleChoice::kDetect;  // kDetect: decided by the rules at the first contact
  std::uint16_t end_z_minus_motions = 0;   // 0: ControllerSettings::end_z_minus_motions
};

// Counters for the status frame and the report.
struct ControllerStatus {
  Mode mode = Mode::kIdle;
  Zone last_zone = Zone::kNone;
  Fault fault = Fault::kNone;
  bool in_contact = false;
  bool chamfered = true;          // rule set chosen at the first contact
  bool chamfer_decided = false;
  bool motion_in_flight = false;
  std::uint16_t z_minus_motions = 0;    // of the current insertion: every Z- issued
  // The end condition's count: Z- that moved the peg, less what the Z+ corrections lifted it
  // (alignment step / insertion step each), in whole insertion steps.
  std::uint16_t z_minus_progress = 0;
  std::uint16_t alignment_motions = 0;  // of the current insertion
  std::uint16_t motions = 0;            // of the current insertion (z_minus + alignment)
  std::uint16_t recurrences = 0;        // of the current insertion: motions replaced (recurrence, rim search)
  std::uint16_t press_take_backs = 0;   // of the current insertion: Z+ after a release (rim_take_back)
  std::uint16_t patterns_learned = 0;   // of the current insertion
  std::uint32_t patterns_learned_total = 0;  // since boot
  std::uint32_t learn_refused = 0;      // network or EKB full
  std::uint32_t learn_vetoed = 0;       // pairs not learned: a monitor vetoed a sample of a measurement
  std::uint32_t recalls = 0;            // network predictions in contact
  std::uint32_t fuzzy_fallbacks = 0;
  std::uint32_t insertions_completed = 0;
  std::uint32_t stale_acks = 0;         // acknowledgements for no motion in flight
  std::uint32_t discarded_windows = 0;  // measurements dropped because a sample was unsafe
  std::uint8_t acquisition_index = 0;   // primitive being acquired (0..12)
  std::uint8_t acquired_pairs = 0;
  std::uint8_t acquisition_misses = 0;  // primitives the rules named no motion for
  std::uint8_t acquisition_mismatches = 0;  // rules named another motion than the offset's
  std::uint16_t acquisition_motions = 0;
  std::uint16_t end_z_minus_motions = 0;  // end condition of the current insertion
};

class NeuralNetworkController {
 public:
  static constexpr std::size_t kOutboxCapacity = Outbox::kCapacity;
  static constexpr std::uint16_t kMaxAverageSamples = MeasurementWindow::kMaxAverageSamples;
  static constexpr std::size_t kRecurrenceWindow = RecurrenceGuard::kRecurrenceWindow;

  // Settings outside their ranges (average_samples 0 or > 64, learn_ratio_permille 0 or > 1000,
  // steps <= 0) are a contract violation. network, rules and sink must outlive the controller.
  NeuralNetworkController(const ControllerSettings& settings, Network& network, RuleBook& rules, KnowledgeSink& sink);

  // Commands. kRefused when the current mode does not allow it (e.g. start while moving, or in
  // fault); nothing changes then.
  [[nodiscard]] Status start_insertion(std::uint64_t now_us, const InsertionRequest& request = {});  // idle/done -> insertion
  // idle/done -> acquisition; kInvalidArgument (nothing changes) for settings outside their ranges.
  [[nodiscard]] Status start_acquisition(std::uint64_t now_us, const KnowledgeAcquisitionSettings& a);
  [[nodiscard]] Status reposition_done(std::uint64_t now_us);          // error recovery -> insertion
  [[nodiscard]] Status clear_fault(std::uint64_t now_us);              // fault -> idle
  // Operator stop: any mode but fault -> idle, with a kStop action if a motion was commanded.
  void stop(std::uint64_t now_us);

  // The robot finished (accepted = true) or refused (false) the motion in flight. The motion has
  // one sequence number, the one the link puts on the wire: the link matches the acknowledgement
  // to it (proto::BoardLink) and the application passes on only those of the controller's motion.
  // An acknowledgement with no motion in flight is counted and ignored; a refusal is a
  // kMotionRejected fault.
  void on_motion_ack(bool accepted, std::uint64_t now_us);
  // A fault found outside the controller (sensor, heartbeat, link, contract): stop and latch
  // (kFault). The limit codes (force, torque, merit) enter error recovery instead, as on_percept.
  void on_fault(Fault code, std::uint64_t now_us);
  // One filtered sample: safety check, then the behaviour of the current mode.
  void on_percept(const Percept& p);
  // Time passing without samples (e.g. the F/T source stalled): checks the motion timeout and the
  // acquisition time limit.
  void on_tick(std::uint64_t now_us);

  // The oldest queued action into out and true; false when none is queued.
  bool take_action(Action& out) { return outbox_.take(out); }
  const ControllerStatus& status() const { return status_; }
  const ControllerSettings& settings() const { return settings_; }
  // Whether motion may be commanded at all (false in error recovery and fault).
  bool motion_enabled() const { return status_.mode != Mode::kErrorRecovery && status_.mode != Mode::kFault; }

 private:
  enum class Phase : std::uint8_t { kMeasure, kAwaitAck };

  // The correction under evaluation (Fig. 3: pattern, motion and F_before).
  struct Correction {
    bool pending = false;
    bool searched = false;  // decided during a rim search: not learned
    bool vetoed = false;    // a monitor vetoed a sample of the measurement it was decided on
    NormalisedWrench pattern;
    MotionPrimitive motion = MotionPrimitive::kNone;
    std::uint32_t merit_before_milli = 0;
  };

  void issue_motion(MotionPrimitive m, std::int32_t amount, MotionPurpose purpose, std::uint64_t now_us);
  void trip(Fault code, Mode next);
  bool safety_check(const Percept& p);
  void begin_measurement();
  void finish(Mode behaviour);
  bool moving() const { return status_.mode == Mode::kInsertion || status_.mode == Mode::kAcquisition; }

  // Insertion, one pass of Fig. 3 per settled measurement.
  void insertion_decide(std::uint64_t now_us);
  void evaluate_correction(const Measurement& m);
  void learn_correction();
  void judge_z_progress(bool contact, const Measurement& m);
  void descend(const Measurement& m, std::uint64_t now_us);
  bool take_back_press(const Measurement& m, std::uint64_t now_us);
  void decide_in_contact(const Measurement& m, std::uint64_t now_us);
  MotionPrimitive recall(const Measurement& m);
  MotionPrimitive steer(MotionPrimitive m, const Measurement& measured);
  void issue_correction(MotionPrimitive m, const Measurement& measured, std::uint64_t now_us);

  // Acquisition.
  void acquisition_decide(std::uint64_t now_us);
  void acquisition_record(MotionPrimitive intended);
  void acquisition_apply(const AcquisitionCommand& c, std::uint64_t now_us);

  ControllerSettings settings_;
  Network* network_;
  RuleBook* rules_;
  KnowledgeSink* sink_;
  ControllerStatus status_;

  Phase phase_ = Phase::kMeasure;
  std::uint64_t motion_sent_us_ = 0;
  bool resume_insertion_ = false;  // error recovery interrupted an insertion

  MeasurementWindow window_;
  Correction correction_;
  EndCondition end_;
  RecurrenceGuard recurrence_;
  RimSearch rim_;
  KnowledgeAcquisition acquisition_;
  Outbox outbox_;
};

}  // namespace ftskill::skill
