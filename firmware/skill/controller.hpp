// firmware/skill/controller.hpp — the neural network controller (NNC) of seed 000 (§3, Fig. 1 and
// Fig. 3) and the ACQ-PKB acquisition behaviour (§4.2.2), as one bounded state machine.
//
// What it does
//   Insertion (Fig. 3): in free space it descends in Z- steps; at contact it recalls the corrective
//   motion for the settled F/T pattern from the network (Fuzzy ARTMAP in the application), asks the
//   robot to make it, measures the pattern again and lets Pattern-Motion Selection decide whether the
//   pair is learned on line (seed 000 Eq. 1, merit figure Eq. 2). Three zones (Fig. 2): learning
//   (F_after < 0.1 F_before), recall only (otherwise, F < F_limit), error recovery (F >= F_limit:
//   stop, fault, wait for a reposition command). The insertion ends after end_z_minus_motions Z-
//   motions (140 in the seed) that moved the peg; a motion back to a recently commanded pose (a
//   cycle) is replaced by the rotation Mz asks for or the translation along the lateral force.
//   Each learned pair is also handed to the knowledge sink: the Enhanced Knowledge Base (EKB)
//   grows from the primitive one.
//   Acquisition (§4.2.2, issue 5 point 4): from the insertion centre, for each of the twelve
//   primitives p: move to an offset from which p is the correction (the opposite direction of p,
//   by a configured distance or angle), descend until the contact presses with record_merit (or a
//   sample reaches the force guard), record the settled
//   normalised pattern, let the fuzzy rules name the motion, store the pair, retreat back to the
//   start. The first contact decides chamfered or chamferless rules. Bounded: each descent has a
//   step limit, each motion an acknowledgement timeout, the whole routine a time limit; any of
//   them, or a force limit, aborts with a fault.
//
// Integration (thread model: one caller, the application's control task)
//   - Construct with the settings and three small seams (function pointer + context, so the
//     controller links against no particular network, rule set or store):
//       Network    predict(pattern) -> primitive (kNone when nothing resonates) and
//                  learn(pattern, primitive) -> Status (kFull when the network is at capacity)
//       RuleBook   classify(pattern, chamfered) -> primitive or kNone; chamfered(pattern) -> bool
//       KnowledgeSink store(pattern, primitive, origin) -> Status
//   - Feed every filtered F/T sample to on_percept() (1 kHz in the application).
//   - Feed robot events: on_motion_ack(), and the commands start_insertion(), start_acquisition(),
//     reposition_done(), stop(), clear_fault(); and faults detected elsewhere (sensor, lost robot
//     heartbeat, link, contract) to on_fault().
//   - After every call drain take_action() until it returns false and turn each Action into a CAN
//     frame (FT_MOTION, FT_STOP, FT_FAULT) or a bookkeeping step (save after learning). A call
//     queues at most three actions; the outbox holds kOutboxCapacity, so draining after every call
//     never overflows (an undrained outbox is a contract violation, not a silent loss).
//
// Safety (DESIGN.md §3): every percept is checked, in every mode, before anything else: |f| or |m|
// over its limit, the merit figure at or over F_limit, or a sample the pipeline marked bad stops
// motion output (a kStop action, then no motion until the operator repositions or clears) and
// raises a kFault action with the code. A measurement window that saw such a sample is discarded:
// nothing is learned from it. Faults are latched; one fault action per cause.
//
// Units: forces in mN, moments in mN·m, merit figure F (Eq. 2, S as DESIGN.md §4.1) in milli-units
// (F x 1000), translations in micrometres, rotations in millidegrees. Integers only, so the host and
// the board decide identically on identical inputs.
//
// Cost: on_percept() is O(1) integer work plus at most one Network::predict, one Network::learn,
// one RuleBook call, one KnowledgeSink::store and one recurrence check (at most 11 candidate
// motions x kRecurrenceWindow remembered poses). No allocation; the object is ~0.7 KiB.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "core/unorm.hpp"
#include "platform/status.hpp"

namespace ftskill::skill {

// A normalised F/T pattern: fx, fy, fz, mx, my, mz in [0,1], 0.5 = zero (DESIGN.md §4.1).
struct Pattern {
  Unorm v[6] = {kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf, kUnormHalf};
};

// One filtered F/T sample as the controller sees it.
struct Percept {
  std::uint64_t time_us = 0;
  Pattern pattern;
  std::uint32_t merit_milli = 0;        // seed 000 Eq. (2) x 1000
  std::int32_t force_mN[3] = {0, 0, 0};
  std::int32_t moment_mNm[3] = {0, 0, 0};
  bool sensor_ok = true;                // false: the F/T pipeline flagged this sample (fault, overload)
};

// Every threshold of seed 000 §3.2.1 is here with the seed's default; the rest are stated as ours.
struct ControllerSettings {
  // seed 000 §3.2.1 "threshold values to secure the operations (40 N for force and 20 N·dm for
  // torque)": on the magnitude of the force and of the moment vector.
  std::uint32_t force_limit_mN = 40000;
  std::uint32_t torque_limit_mNm = 2000;
  // F_limit of Fig. 2 on the merit figure (Eq. 2); 40 with S=100 in N·m equals the seed's 40 N.
  std::uint32_t merit_limit_milli = 40000;
  // Eq. (1): learn when F_after < learn_ratio_permille/1000 x F_before (0.1 in the seed; the seed
  // warns that >= 0.3 over-trains).
  std::uint16_t learn_ratio_permille = 100;
  // End condition: Z- motions of a successful insertion (140 in the seed, §3.2.1 and §4.3).
  std::uint16_t end_z_minus_motions = 140;
  // --- not numbers of the seed (ours, documented in docs/controller.md) ---
  // F at or above this is contact; below it the arm is in free space (1 N).
  std::uint32_t contact_merit_milli = 1000;
  // Seed §3.2.1: on-line learning starts once "a minimum force value has been reached" (no number
  // given). Pattern-Motion Selection learns a pair only when F_before is at least this; the default
  // is the contact threshold. A cell should set it to the firmness its PKB was recorded at
  // (AcquisitionSettings::record_merit_milli; `ftskill sim` does): in the simulated cell a lighter
  // contact's pattern mixes a saturated lateral force with a residual Mz, and learned as a
  // translation it took over the ACQ-PKB's rotation states (Table II 14/16 at 1 N, 16/16 at 8 N).
  std::uint32_t learn_min_merit_milli = 1000;
  std::int32_t insertion_step_um = 100;   // Z- step (free space and predicted Z-)
  std::int32_t alignment_step_um = 100;   // DESIGN.md §4.2: 0.1 mm
  std::int32_t alignment_step_mdeg = 100; // DESIGN.md §4.2: 0.1 deg
  // A measurement after a motion: skip settle_samples percepts after the acknowledgement, then
  // average average_samples percepts (1 <= average_samples <= 64).
  std::uint16_t settle_samples = 20;
  std::uint16_t average_samples = 8;
  std::uint32_t motion_timeout_us = 2000000;  // robot must acknowledge a motion within this
  std::uint16_t max_insertion_motions = 1000; // bounded insertion: more is a fault
  // End condition (seed §3.2.1 "incremental motions during a successful insertion"): a Z- motion
  // counts towards end_z_minus_motions only when it moved the peg. The board knows only forces,
  // so the contact state after the motion decides: it counts when the measurement after it is free
  // space, or its merit figure rose by less than z_progress_merit_milli over the measurement
  // before it; a Z- that the parts absorbed (pressing on a chamfer or a rim: a blocked 0.3 mm
  // step of the simulated cell adds 10-15 N) is issued and reported, but not counted. A Z+
  // correction takes back what it lifted (alignment step / insertion step). A Z- right after one
  // that did not move the peg is treated as a recurrence (below): it would only press harder.
  std::uint32_t z_progress_merit_milli = 2000;
  // Recurring contact states (seed §4.3: "erratic motions do not recur"): the controller keeps the
  // commanded poses (x, y, z, Rz) of its last kRecurrenceWindow decisions since the last counted
  // Z-. A recalled motion that would return the peg to one of them (X+ then X-, a
  // three-cycle X- / X+Y- / Y+, Z- pressing then Z+ Z+ Z+ ...) is replaced: by Rz+ / Rz- after the
  // sign of the measured Mz (a cycle at the entrance is the rotation jam whose Mz the lateral
  // forces hide); a rotation cycle, or one without Mz, by the translation along the measured
  // lateral force; with neither, by the rotation that follows the last one made (Rz- first).
  // A component has a sign when it is more than rotation_deadband from 0.5. false: the network's
  // (or the rules') motion always goes out.
  bool rotate_on_recurrence = true;
  Unorm rotation_deadband = kUnormOne / 40;  // 0.025 of the pattern range around 0.5 (Mz ~ 0)
  // A recurrence never turns the peg further than this from where the insertion started (the seed's
  // offsets are 0.8 deg; a chamferless peg flat on the top face shows friction Mz of either sign).
  std::int32_t max_recovery_rotation_mdeg = 3000;
  // After a recurrence chose the rotation Mz asks for, recalled translations become further steps
  // of that rotation while Mz keeps its sign (and within max_recovery_rotation_mdeg); a Z-, a
  // rotation, a counted Z- or Mz losing its sign ends the run.
  bool rotation_runs = true;
  // A rotation after which |Mz| grew by more than this (mN m) did not turn the peg (the servo
  // winds up against a jam): the same rotation is then treated as a recurrence and not repeated.
  std::int32_t rotation_block_mNm = 20;
  // Rim search (chamferless rules only): a rotated chamferless peg lands flat on the rim and its
  // wrench carries no twist (docs/fuzzy.md), so no rule names the rotation. After a Z- that the
  // parts absorbed, the peg stays pressed (no further Z-) and is turned in alignment steps, one
  // direction up to rim_search_span_mdeg from where the search began, then the other; each
  // measurement whose merit figure is still within rim_release_milli of the blocked press turns
  // it once more. A drop by more (the peg started into the hole), a counted Z-, a limit or the
  // end of both sweeps ends the search; the network decides again. Nothing decided while a search
  // is under way is learned: the contact that let go was found by searching, its pattern (flat
  // press, friction moments) did not name the motion. false: no rim search.
  bool rim_search = true;
  std::int32_t rim_search_span_mdeg = 1200;
  std::uint32_t rim_release_milli = 3000;
  // The search turns the peg only while Mx and My are within this of 0.5 (0.03 N m at the sim's
  // 0.4 N m full scale): a larger moment is the side the peg overhangs, and the network's
  // translation goes first.
  Unorm rim_overhang = kUnormOne * 3 / 80;
  // The press taken back (chamferless rules with rim_search only): the controller keeps how far
  // the commanded height is below the contact (the Z- steps the parts absorbed, less the Z+
  // corrections since). A measurement in free space while that is above zero is a release from a
  // pressed contact (the peg slid or snapped off the rim, or started into the hole, where the
  // servo has already taken it down by that much): the next motion is a Z+ by the pressed depth,
  // not a Z-, so the next contact starts from the height of the last one and is one insertion
  // step firm. Without it the Z- lands that much deeper (the simulated cell: 0.4 mm pressed +
  // 0.3 mm, 35 N and the 40 N limit). The lift is one Z+ motion of that many um (at most the
  // insertion's Z- steps; the application saturates a step at 65,535 um), the end condition's
  // depth is not changed (the absorbed steps were never counted). false: free space always descends.
  bool rim_take_back = true;
  bool fuzzy_fallback = true;  // when the network predicts nothing, ask the fuzzy rules
  bool online_learning = true; // false: recall only (the zones are still reported, SW never closes)
};

struct AcquisitionSettings {
  std::int32_t offset_um = 1000;        // lateral offset from the centre (seed: 1-2 mm vision error)
  std::int32_t offset_mdeg = 2000;      // Rz offset
  std::int32_t descent_step_um = 100;   // Z- step of the guarded descent
  std::uint16_t max_descent_steps = 200;
  // The descent presses until the settled merit reaches record_merit_milli, then records: the
  // pattern must be clearly "pos"/"neg" for the fuzzy rules (their default limits 0.4/0.6 are 8 N
  // at a 40 N full scale), so a first touch at contact_merit is too light to name anything.
  std::uint32_t record_merit_milli = 8000;
  // Force guard: a sample at or above this merit ends the descent at once, well below F_limit.
  std::uint32_t guard_merit_milli = 15000;
  std::uint64_t timeout_us = 300000000; // the whole routine (300 s)
};

// How the rule set (chamfered / chamferless) of an insertion is chosen; ROBOT_COMMAND insert option.
enum class RuleChoice : std::uint8_t { kDetect = 0, kChamfered = 1, kChamferless = 2 };
struct InsertionRequest {
  RuleChoice rules = RuleChoice::kDetect;  // kDetect: decided by the rules at the first contact
  std::uint16_t end_z_minus_motions = 0;   // 0: ControllerSettings::end_z_minus_motions
};

enum class Mode : std::uint8_t {
  kIdle = 0,
  kInsertion = 1,
  kAcquisition = 2,
  kDone = 3,           // end condition reached (insertion) or twelve primitives visited (acquisition)
  kErrorRecovery = 4,  // F >= F_limit: stopped, waiting for reposition_done()
  kFault = 5,          // latched fault: stopped, waiting for clear_fault()
};

// Fig. 2 zones of the last evaluated correction.
enum class Zone : std::uint8_t { kNone = 0, kLearning = 1, kRecall = 2, kErrorRecovery = 3 };

enum class FaultCode : std::uint8_t {
  kNone = 0,
  kForceLimit = 1,
  kTorqueLimit = 2,
  kMeritLimit = 3,
  kSensorFault = 4,
  kHeartbeatLost = 5,
  kMotionTimeout = 6,
  kMotionRejected = 7,
  kNoContact = 8,        // acquisition descent hit max_descent_steps
  kAcquisitionTimeout = 9,
  kNoPrediction = 10,    // neither network nor rules named a motion in contact
  kMotionBudget = 11,    // insertion exceeded max_insertion_motions
  kLinkFault = 12,       // CAN link: bus-off, E2E failure, queue full on a safety frame
  kContract = 13,        // internal contract violation reported by the port
};
const char* to_string(FaultCode c);
const char* to_string(Mode m);
const char* to_string(Zone z);

enum class MotionPurpose : std::uint8_t {
  kInsertion = 0,          // Z- step (free space, or predicted Z-)
  kAlignment = 1,          // recalled correction in contact
  kAcquisitionOffset = 2,
  kAcquisitionDescent = 3,
  kAcquisitionRetreat = 4, // back up by the distance descended
  kAcquisitionReturn = 5,  // undo the offset
};

enum class ActionKind : std::uint8_t {
  kMotion = 0,      // send FT_MOTION(sequence, primitive, amount)
  kStop = 1,        // send FT_STOP; no motion follows until recovered
  kFault = 2,       // send FT_FAULT(code)
  kLearned = 3,     // a pair was learned (network and EKB changed): schedule a save
  kFinished = 4,    // insertion end condition reached / acquisition complete
};

struct Action {
  ActionKind kind = ActionKind::kMotion;
  std::uint16_t sequence = 0;      // kMotion: the sequence the acknowledgement must carry
  MotionPrimitive primitive = MotionPrimitive::kNone;
  std::int32_t amount = 0;         // kMotion: um (translations, per axis) or mdeg (Rz)
  MotionPurpose purpose = MotionPurpose::kInsertion;
  FaultCode fault = FaultCode::kNone;  // kFault, kStop: the cause
  Mode mode = Mode::kIdle;         // kFinished: which behaviour finished
};

enum class KnowledgeOrigin : std::uint8_t { kAcquired = 0, kEnhanced = 1 };

struct Network {
  void* context = nullptr;
  MotionPrimitive (*predict)(void* context, const Pattern& p) = nullptr;
  Status (*learn)(void* context, const Pattern& p, MotionPrimitive m) = nullptr;
};
struct RuleBook {
  void* context = nullptr;
  MotionPrimitive (*classify)(void* context, const Pattern& p, bool chamfered) = nullptr;
  bool (*chamfered)(void* context, const Pattern& p) = nullptr;
};
struct KnowledgeSink {
  void* context = nullptr;
  Status (*store)(void* context, const Pattern& p, MotionPrimitive m, KnowledgeOrigin origin) = nullptr;
};

// ---- Pattern-Motion Selection (seed 000 §3.2.1, Fig. 1 switch SW, Fig. 2 zones) ----
struct SelectionInput {
  std::uint32_t merit_before_milli;
  std::uint32_t merit_after_milli;
  MotionPrimitive motion;  // the recalled correction that was applied
};
struct SelectionDecision {
  Zone zone;
  bool learn;  // close SW: learn the pair and add it to the EKB
};
// Zone: error recovery if either merit >= merit_limit; learning if Eq. (1) holds; else recall.
// learn is true only in the learning zone, for a motion not along Z (neither Z+ nor Z-), when the
// arm was not in free space (merit_before >= contact_merit) and online_learning is set. Integer and exact:
// F_after x 1000 < ratio x F_before in 64 bits. O(1).
SelectionDecision select_pattern_motion(const SelectionInput& in, const ControllerSettings& s);

// The primitive whose ARTb vector (DESIGN.md §4.2) is nearest to v: each axis is read as -1 below
// 0.25, +1 above 0.75, else 0; kNone when that direction is no primitive. O(12 x 6).
MotionPrimitive primitive_from_vector(const Unorm v[6]);
// X+ <-> X-, Y+ <-> Y-, Z+ <-> Z-, Rz+ <-> Rz-, X+Y+ <-> X-Y-, X+Y- <-> X-Y+; kNone stays kNone.
MotionPrimitive opposite(MotionPrimitive m);
constexpr bool is_rotation(MotionPrimitive m) {
  return m == MotionPrimitive::kRzPlus || m == MotionPrimitive::kRzMinus;
}
constexpr bool is_along_z(MotionPrimitive m) {
  return m == MotionPrimitive::kZPlus || m == MotionPrimitive::kZMinus;
}

// Counters for the status frame and the report.
struct ControllerStatus {
  Mode mode = Mode::kIdle;
  Zone last_zone = Zone::kNone;
  FaultCode fault = FaultCode::kNone;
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
  std::uint16_t recurrences = 0;        // of the current insertion: translations replaced by Rz
  std::uint16_t press_take_backs = 0;   // of the current insertion: Z+ after a release (rim_take_back)
  std::uint16_t patterns_learned = 0;   // of the current insertion
  std::uint32_t patterns_learned_total = 0;  // since boot
  std::uint32_t learn_refused = 0;      // network or EKB full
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
  static constexpr std::size_t kOutboxCapacity = 8;
  static constexpr std::uint16_t kMaxAverageSamples = 64;
  static constexpr std::size_t kRecurrenceWindow = 16;  // commanded poses remembered (x, y, z, Rz)

  // Settings outside their ranges (average_samples 0 or > 64, learn_ratio_permille 0 or > 1000,
  // steps <= 0, a seam without its functions) are a contract violation.
  NeuralNetworkController(const ControllerSettings& settings, const Network& network, const RuleBook& rules,
                          const KnowledgeSink& sink);

  // Commands. kRefused when the current mode does not allow it (e.g. start while moving, or in
  // fault); nothing changes then.
  [[nodiscard]] Status start_insertion(std::uint64_t now_us, const InsertionRequest& request = {});  // idle/done -> insertion
  [[nodiscard]] Status start_acquisition(std::uint64_t now_us, const AcquisitionSettings& a);
  [[nodiscard]] Status reposition_done(std::uint64_t now_us);          // error recovery -> insertion
  [[nodiscard]] Status clear_fault(std::uint64_t now_us);              // fault -> idle
  // Operator stop: any mode but fault -> idle, with a kStop action if a motion was commanded.
  void stop(std::uint64_t now_us);

  // The robot finished (accepted = true) or refused (false) motion `sequence`. An acknowledgement
  // for no motion in flight is counted and ignored; a refusal is a kMotionRejected fault.
  void on_motion_ack(std::uint16_t sequence, bool accepted, std::uint64_t now_us);
  // A fault found outside the controller (sensor, heartbeat, link, contract): stop and latch
  // (kFault). The limit codes (force, torque, merit) enter error recovery instead, as on_percept.
  void on_fault(FaultCode code, std::uint64_t now_us);
  // One filtered sample: safety check, then the behaviour of the current mode.
  void on_percept(const Percept& p);
  // Time passing without samples (e.g. the F/T source stalled): checks the motion timeout and the
  // acquisition time limit.
  void on_tick(std::uint64_t now_us);

  bool take_action(Action& out);
  const ControllerStatus& status() const { return status_; }
  const ControllerSettings& settings() const { return settings_; }
  // Whether motion may be commanded at all (false in error recovery and fault).
  bool motion_enabled() const { return status_.mode != Mode::kErrorRecovery && status_.mode != Mode::kFault; }

 private:
  enum class Phase : std::uint8_t { kMeasure, kAwaitAck };
  enum class AcqStep : std::uint8_t { kFreeSpace, kOffset, kDescend, kRetreat, kReturn };

  void push(const Action& a);
  void issue_motion(MotionPrimitive m, std::int32_t amount, MotionPurpose purpose, std::uint64_t now_us);
  void trip(FaultCode code, Mode next, std::uint64_t now_us);
  bool safety_check(const Percept& p);
  void begin_measurement();
  bool accumulate(const Percept& p);  // true when a settled measurement is complete
  void insertion_decide(std::uint64_t now_us);
  void count_z_progress(bool contact);
  bool take_back_press(std::uint64_t now_us);
  MotionPrimitive rim_search(MotionPrimitive m);
  MotionPrimitive avoid_recurrence(MotionPrimitive m);
  bool visited(MotionPrimitive m) const;
  void remember_pose();
  void step_pose(MotionPrimitive m, std::int32_t out[4]) const;
  void acquisition_begin_primitive(std::uint64_t now_us);
  void acquisition_decide(std::uint64_t now_us);
  void acquisition_after_motion(std::uint64_t now_us);
  void acquisition_record();
  void finish(Mode behaviour);

  ControllerSettings settings_;
  AcquisitionSettings acq_;
  Network network_;
  RuleBook rules_;
  KnowledgeSink sink_;
  ControllerStatus status_;

  Phase phase_ = Phase::kMeasure;
  std::uint16_t sequence_ = 0;
  std::uint64_t motion_sent_us_ = 0;
  MotionPurpose in_flight_purpose_ = MotionPurpose::kInsertion;

  // Measurement window.
  std::uint16_t skip_left_ = 0;
  std::uint16_t averaged_ = 0;
  bool window_unsafe_ = false;
  bool window_guard_hit_ = false;
  std::uint32_t sum_[6] = {};
  std::uint64_t merit_sum_ = 0;
  std::int64_t mz_sum_ = 0;
  std::int32_t measured_mz_ = 0;  // mN m, averaged like the pattern
  Pattern measured_;
  std::uint32_t measured_merit_ = 0;

  // The correction under evaluation (Fig. 3: pattern, motion and F_before).
  bool pending_ = false;
  Pattern pending_pattern_;
  MotionPrimitive pending_motion_ = MotionPrimitive::kNone;
  std::uint32_t pending_before_ = 0;

  // End condition: the Z- under evaluation and the merit before it.
  bool z_check_ = false;
  std::uint32_t z_before_ = 0;
  std::int32_t depth_um_ = 0;  // depth the counted Z- made, less the Z+ lifts (>= 0)
  bool z_blocked_ = false;     // the motion before this measurement was a Z- that did not move the peg
  std::int32_t pressed_um_ = 0;  // commanded height below the contact: absorbed Z-, less Z+ since (>= 0)
  // Recurrence: commanded pose of the insertion (um, um, mdeg) and the last contact decisions' poses.
  std::int32_t pose_[4] = {0, 0, 0, 0};  // x, y, z (um), Rz (mdeg)
  std::int32_t visited_[kRecurrenceWindow][4] = {};
  std::size_t visited_count_ = 0;
  std::size_t visited_next_ = 0;
  MotionPrimitive last_rotation_ = MotionPrimitive::kNone;
  MotionPrimitive last_motion_ = MotionPrimitive::kNone;  // the last contact decision's motion
  MotionPrimitive rotation_run_ = MotionPrimitive::kNone; // the rotation jam being turned out
  MotionPrimitive rotation_blocked_ = MotionPrimitive::kNone;  // the last rotation wound up Mz
  std::int32_t mz_before_ = 0;  // Mz (mN m) of the measurement the last motion was decided on
  // Rim search (ControllerSettings::rim_search).
  bool rim_active_ = false;
  bool pending_searched_ = false;  // the pending motion was decided during a rim search: not learned
  bool rim_reversed_ = false;  // the second sweep (the other direction) is under way
  MotionPrimitive rim_dir_ = MotionPrimitive::kNone;
  std::int32_t rim_origin_mdeg_ = 0;  // commanded Rz where the search began
  std::uint32_t rim_merit_ = 0;       // merit figure of the blocked press

  // Acquisition.
  AcqStep acq_step_ = AcqStep::kOffset;
  std::uint16_t descent_steps_ = 0;
  bool offset_made_ = false;
  bool resume_insertion_ = false;  // error recovery interrupted an insertion
  std::uint64_t acq_started_us_ = 0;

  Action outbox_[kOutboxCapacity];
  std::size_t out_head_ = 0;
  std::size_t out_count_ = 0;
};

// Pre-train the network on a knowledge base (GVN-PKB or ACQ-PKB): every pair once per epoch, in
// order (seed 000 §3.2.1: epochs = 2). pair_at(context, i, pattern, motion) returns false past the
// end. Pairs whose motion is kNone or invalid are skipped and counted. Returns kFull (and stops)
// when the network refuses a pair; learned/skipped report what happened. O(epochs x pairs x learn).
struct PretrainReport {
  std::uint32_t learned = 0;
  std::uint32_t skipped = 0;
};
[[nodiscard]] Status pretrain(const Network& network,
                              bool (*pair_at)(void* context, std::size_t i, Pattern& p, MotionPrimitive& m),
                              void* context, std::uint8_t epochs, PretrainReport& report);

}  // namespace ftskill::skill
