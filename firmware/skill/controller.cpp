#include "skill/controller.hpp"

#include "core/contract.hpp"

namespace ftskill::skill {

namespace {

constexpr std::uint64_t square(std::int32_t v) {
  const std::int64_t w = v;
  return static_cast<std::uint64_t>(w * w);
}

constexpr std::uint64_t magnitude_squared(const std::int32_t v[3]) { return square(v[0]) + square(v[1]) + square(v[2]); }

constexpr std::uint64_t limit_squared(std::uint32_t limit) {
  return static_cast<std::uint64_t>(limit) * static_cast<std::uint64_t>(limit);
}

}  // namespace

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kIdle: return "idle";
    case Mode::kInsertion: return "insertion";
    case Mode::kAcquisition: return "acquisition";
    case Mode::kDone: return "done";
    case Mode::kErrorRecovery: return "error-recovery";
    case Mode::kFault: return "fault";
  }
  return "unknown";
}

NeuralNetworkController::NeuralNetworkController(const ControllerSettings& settings, Network& network,
                                                 RuleBook& rules, KnowledgeSink& sink)
    : settings_(settings), network_(&network), rules_(&rules), sink_(&sink), end_(settings) {
  FTSKILL_EXPECT(settings.average_samples >= 1 && settings.average_samples <= kMaxAverageSamples);
  FTSKILL_EXPECT(settings.learn_ratio_permille >= 1 && settings.learn_ratio_permille <= 1000);
  FTSKILL_EXPECT(settings.insertion_step_um > 0 && settings.alignment_step_um > 0 && settings.alignment_step_mdeg > 0);
}

// ---- motion, faults and measurements ------------------------------------------------------------

void NeuralNetworkController::issue_motion(MotionPrimitive m, std::int32_t amount, MotionPurpose purpose,
                                           std::uint64_t now_us) {
  Action a;
  a.kind = ActionKind::kMotion;
  a.primitive = m;
  a.amount = amount;
  a.purpose = purpose;
  outbox_.push(a);
  phase_ = Phase::kAwaitAck;
  motion_sent_us_ = now_us;
  window_.clear_guard();
  status_.motion_in_flight = true;
  if (status_.mode == Mode::kAcquisition) ++status_.acquisition_motions;
}

void NeuralNetworkController::trip(Fault code, Mode next) {
  Action stop;
  stop.kind = ActionKind::kStop;
  stop.fault = code;
  outbox_.push(stop);
  Action fault;
  fault.kind = ActionKind::kFault;
  fault.fault = code;
  outbox_.push(fault);
  if (correction_.pending || phase_ == Phase::kMeasure) ++status_.discarded_windows;
  if (next == Mode::kErrorRecovery) resume_insertion_ = status_.mode == Mode::kInsertion;
  correction_.pending = false;
  phase_ = Phase::kMeasure;
  status_.motion_in_flight = false;
  status_.fault = code;
  status_.mode = next;
  if (next == Mode::kErrorRecovery) status_.last_zone = Zone::kErrorRecovery;
}

bool NeuralNetworkController::safety_check(const Percept& p) {
  if (!p.sensor_ok) {
    trip(Fault::kSensorFault, Mode::kFault);
    return false;
  }
  if (magnitude_squared(p.force_mN) >= limit_squared(settings_.force_limit_mN)) {
    trip(Fault::kForceLimit, Mode::kErrorRecovery);
    return false;
  }
  if (magnitude_squared(p.moment_mNm) >= limit_squared(settings_.torque_limit_mNm)) {
    trip(Fault::kTorqueLimit, Mode::kErrorRecovery);
    return false;
  }
  if (p.merit_milli >= settings_.merit_limit_milli) {
    trip(Fault::kMeritLimit, Mode::kErrorRecovery);
    return false;
  }
  return true;
}

void NeuralNetworkController::begin_measurement() {
  phase_ = Phase::kMeasure;
  window_.begin(settings_.settle_samples, settings_.average_samples);
}

void NeuralNetworkController::finish(Mode behaviour) {
  Action a;
  a.kind = ActionKind::kFinished;
  a.mode = behaviour;
  outbox_.push(a);
  if (behaviour == Mode::kInsertion) ++status_.insertions_completed;
  status_.mode = Mode::kDone;
  status_.motion_in_flight = false;
  correction_.pending = false;
}

// ---- commands and events ------------------------------------------------------------------------

Status NeuralNetworkController::start_insertion(std::uint64_t, const InsertionRequest& request) {
  if (status_.mode != Mode::kIdle && status_.mode != Mode::kDone) return Status::kRefused;
  status_.end_z_minus_motions =
      request.end_z_minus_motions != 0 ? request.end_z_minus_motions : settings_.end_z_minus_motions;
  status_.chamfer_decided = request.rules != RuleChoice::kDetect;
  if (status_.chamfer_decided) status_.chamfered = request.rules == RuleChoice::kChamfered;
  status_.mode = Mode::kInsertion;
  status_.z_minus_motions = 0;
  status_.z_minus_progress = 0;
  status_.alignment_motions = 0;
  status_.motions = 0;
  status_.recurrences = 0;
  status_.press_take_backs = 0;
  status_.patterns_learned = 0;
  status_.last_zone = Zone::kNone;
  status_.in_contact = false;
  end_.start();
  recurrence_.start();
  rim_.cancel();
  correction_.pending = false;
  begin_measurement();
  return Status::kOk;
}

Status NeuralNetworkController::start_acquisition(std::uint64_t now_us, const KnowledgeAcquisitionSettings& a) {
  if (status_.mode != Mode::kIdle && status_.mode != Mode::kDone) return Status::kRefused;
  if (!ok(acquisition_.start(a, now_us))) return Status::kInvalidArgument;
  status_.mode = Mode::kAcquisition;
  status_.acquisition_index = 0;
  status_.acquired_pairs = 0;
  status_.acquisition_misses = 0;
  status_.acquisition_mismatches = 0;
  status_.acquisition_motions = 0;
  status_.chamfer_decided = false;
  status_.in_contact = false;
  correction_.pending = false;
  acquisition_apply(acquisition_.begin(), now_us);
  return Status::kOk;
}

Status NeuralNetworkController::reposition_done(std::uint64_t) {
  if (status_.mode != Mode::kErrorRecovery) return Status::kRefused;
  status_.fault = Fault::kNone;
  if (resume_insertion_) {
    status_.mode = Mode::kInsertion;
    correction_.pending = false;
    end_.repositioned();  // the arm was repositioned: the interrupted Z- is not judged
    rim_.cancel();
    recurrence_.repositioned();
    begin_measurement();
  } else {
    status_.mode = Mode::kIdle;  // an interrupted acquisition is not resumed: it starts again
  }
  return Status::kOk;
}

Status NeuralNetworkController::clear_fault(std::uint64_t) {
  if (status_.mode != Mode::kFault && status_.mode != Mode::kErrorRecovery) return Status::kRefused;
  status_.mode = Mode::kIdle;
  status_.fault = Fault::kNone;
  correction_.pending = false;
  phase_ = Phase::kMeasure;
  return Status::kOk;
}

void NeuralNetworkController::stop(std::uint64_t) {
  if (status_.mode == Mode::kFault) return;
  if (moving()) {
    Action a;
    a.kind = ActionKind::kStop;
    outbox_.push(a);
  }
  status_.mode = Mode::kIdle;
  status_.motion_in_flight = false;
  correction_.pending = false;
  phase_ = Phase::kMeasure;
}

void NeuralNetworkController::on_motion_ack(bool accepted, std::uint64_t) {
  if (!moving() || phase_ != Phase::kAwaitAck) {
    ++status_.stale_acks;
    return;
  }
  if (!accepted) {
    trip(Fault::kMotionRejected, Mode::kFault);
    return;
  }
  status_.motion_in_flight = false;
  begin_measurement();
}

void NeuralNetworkController::on_fault(Fault code, std::uint64_t) {
  if (status_.mode == Mode::kFault || code == Fault::kNone) return;
  const bool limit = code == Fault::kForceLimit || code == Fault::kTorqueLimit || code == Fault::kMeritLimit;
  if (limit && status_.mode == Mode::kErrorRecovery) return;
  trip(code, limit ? Mode::kErrorRecovery : Mode::kFault);
}

void NeuralNetworkController::on_tick(std::uint64_t now_us) {
  if (!moving()) return;
  if (phase_ == Phase::kAwaitAck && now_us - motion_sent_us_ > settings_.motion_timeout_us) {
    trip(Fault::kMotionTimeout, Mode::kFault);
    return;
  }
  if (status_.mode == Mode::kAcquisition && acquisition_.expired(now_us)) {
    trip(Fault::kAcquisitionTimeout, Mode::kFault);
  }
}

void NeuralNetworkController::on_percept(const Percept& p) {
  if (status_.mode == Mode::kFault || status_.mode == Mode::kErrorRecovery) return;
  if (!safety_check(p)) return;
  on_tick(p.time_us);
  if (!moving()) return;
  if (status_.mode == Mode::kAcquisition) window_.note_guard(p, acquisition_.guard_merit_milli());
  if (phase_ != Phase::kMeasure) return;
  if (!window_.accumulate(p)) return;
  if (status_.mode == Mode::kInsertion) {
    insertion_decide(p.time_us);
  } else {
    acquisition_decide(p.time_us);
  }
}

// ---- insertion (seed 000 Fig. 3) ----------------------------------------------------------------

// One pass per settled measurement: evaluate the last correction, judge the last Z-, check the end
// and the budget, then descend (free space) or decide a correction (contact).
void NeuralNetworkController::insertion_decide(std::uint64_t now_us) {
  const Measurement& m = window_.result();
  const bool contact = m.merit_milli >= settings_.contact_merit_milli;
  status_.in_contact = contact;
  if (correction_.pending) evaluate_correction(m);
  judge_z_progress(contact, m);
  recurrence_.rotation_check(contact, m.mz_mNm, settings_);
  if (end_.reached(status_.end_z_minus_motions)) {
    finish(Mode::kInsertion);
    return;
  }
  if (status_.motions >= settings_.max_insertion_motions) {
    trip(Fault::kMotionBudget, Mode::kFault);
    return;
  }
  if (!contact) {
    if (!take_back_press(m, now_us)) descend(m, now_us);
    return;
  }
  decide_in_contact(m, now_us);
}

// Pattern-Motion Selection on the correction that was pending, with this measurement as F_after.
void NeuralNetworkController::evaluate_correction(const Measurement& m) {
  const SelectionDecision d =
      select_pattern_motion({correction_.merit_before_milli, m.merit_milli, correction_.motion}, settings_);
  status_.last_zone = d.zone;
  if (d.learn && !correction_.searched) {
    if (correction_.vetoed || window_.vetoed()) {
      ++status_.learn_vetoed;  // a monitor said a sample of F_before or F_after is not to be learned from
    } else {
      learn_correction();
    }
  }
  correction_.pending = false;
}

void NeuralNetworkController::learn_correction() {
  if (!ok(network_->learn(correction_.pattern, correction_.motion))) {
    ++status_.learn_refused;
    return;
  }
  ++status_.patterns_learned;
  ++status_.patterns_learned_total;
  if (!ok(sink_->store(correction_.pattern, correction_.motion, KnowledgeOrigin::kEnhanced))) {
    ++status_.learn_refused;  // the network learned; the EKB store is full
  }
  Action a;
  a.kind = ActionKind::kLearned;
  a.primitive = correction_.motion;
  outbox_.push(a);
}

// The Z- issued before this measurement: a counted one is a new situation for the other parts.
void NeuralNetworkController::judge_z_progress(bool contact, const Measurement& m) {
  if (end_.judge(contact, m.merit_milli) != EndCondition::Verdict::kMoved) return;
  recurrence_.progressed();
  rim_.cancel();
  status_.z_minus_progress = end_.progress();
}

// Free space: descend; nothing to evaluate afterwards (§3.2.1: no learning in free space).
void NeuralNetworkController::descend(const Measurement& m, std::uint64_t now_us) {
  ++status_.z_minus_motions;
  ++status_.motions;
  end_.z_minus_issued(m.merit_milli);
  recurrence_.descended(settings_);
  issue_motion(MotionPrimitive::kZMinus, settings_.insertion_step_um, MotionPurpose::kInsertion, now_us);
}

// A free-space measurement of a chamferless insertion while the commanded height is below the
// contact it left (ControllerSettings::rim_take_back): lift by the pressed depth instead of the Z-.
// true when that motion went out. O(1).
bool NeuralNetworkController::take_back_press(const Measurement& m, std::uint64_t now_us) {
  if (!settings_.rim_take_back || !settings_.rim_search || !status_.chamfer_decided || status_.chamfered ||
      end_.pressed_um() <= 0) {
    return false;
  }
  const std::int32_t lift = end_.take_press();
  rim_.cancel();
  recurrence_.lifted(lift, m.mz_mNm);
  ++status_.alignment_motions;
  ++status_.motions;
  ++status_.press_take_backs;
  issue_motion(MotionPrimitive::kZPlus, lift, MotionPurpose::kAlignment, now_us);
  return true;
}

// Contact: the rule set at the first contact, the recalled correction, steered past a rim or a
// recurrence, goes out and is evaluated at the next measurement.
void NeuralNetworkController::decide_in_contact(const Measurement& m, std::uint64_t now_us) {
  if (!status_.chamfer_decided) {
    status_.chamfered = rules_->chamfered(m.pattern);
    status_.chamfer_decided = true;
  }
  const MotionPrimitive recalled = recall(m);
  if (!is_valid_primitive(static_cast<std::uint8_t>(recalled))) {
    trip(Fault::kNoPrediction, Mode::kErrorRecovery);
    return;
  }
  issue_correction(steer(recalled, m), m, now_us);
}

// The network's motion, or the rules' when it knows nothing (fuzzy_fallback).
MotionPrimitive NeuralNetworkController::recall(const Measurement& m) {
  MotionPrimitive motion = network_->predict(m.pattern);
  ++status_.recalls;
  if (motion == MotionPrimitive::kNone && settings_.fuzzy_fallback) {
    motion = rules_->classify(m.pattern, status_.chamfered);
    if (motion != MotionPrimitive::kNone) ++status_.fuzzy_fallbacks;
  }
  return motion;
}

// The rim search's rotation, or the recurrence guard's replacement of m; replacements are counted.
MotionPrimitive NeuralNetworkController::steer(MotionPrimitive m, const Measurement& measured) {
  const MotionPrimitive turned = rim_.next(measured, !status_.chamfered, end_.blocked(), recurrence_.rz_mdeg(),
                                           recurrence_.last_rotation(), settings_);
  MotionPrimitive out = turned;
  if (turned != MotionPrimitive::kNone) {
    recurrence_.remember();
  } else {
    out = recurrence_.avoid(m, measured.pattern, end_.blocked(), settings_);
  }
  if (out != m) ++status_.recurrences;
  return out;
}

void NeuralNetworkController::issue_correction(MotionPrimitive m, const Measurement& measured, std::uint64_t now_us) {
  recurrence_.made(m, measured.mz_mNm, settings_);
  if (m == MotionPrimitive::kZPlus) {
    end_.z_plus_issued();
    status_.z_minus_progress = end_.progress();
  }
  std::int32_t amount = settings_.alignment_step_um;
  MotionPurpose purpose = MotionPurpose::kAlignment;
  if (m == MotionPrimitive::kZMinus) {
    amount = settings_.insertion_step_um;
    purpose = MotionPurpose::kInsertion;
    ++status_.z_minus_motions;
    end_.z_minus_issued(measured.merit_milli);
  } else {
    if (is_rotation(m)) amount = settings_.alignment_step_mdeg;
    ++status_.alignment_motions;
  }
  ++status_.motions;
  correction_.pending = true;
  correction_.pattern = measured.pattern;
  correction_.motion = m;
  correction_.merit_before_milli = measured.merit_milli;
  correction_.searched = rim_.active();
  correction_.vetoed = window_.vetoed();
  issue_motion(m, amount, purpose, now_us);
}

// ---- acquisition (seed 000 §4.2.2) --------------------------------------------------------------

void NeuralNetworkController::acquisition_decide(std::uint64_t now_us) {
  if (acquisition_.expired(now_us)) {
    trip(Fault::kAcquisitionTimeout, Mode::kFault);
    return;
  }
  const Measurement& m = window_.result();
  const AcquisitionDecision d = acquisition_.on_measurement(m.merit_milli, window_.guard_hit());
  if (d.record) acquisition_record(d.recorded);
  if (d.returned) status_.in_contact = false;
  status_.acquisition_index = acquisition_.index();
  acquisition_apply(d.next, now_us);
}

// The rules name the motion for the settled pattern; the pair is stored (misses and mismatches
// counted).
void NeuralNetworkController::acquisition_record(MotionPrimitive intended) {
  const Measurement& m = window_.result();
  const bool contact = m.merit_milli >= settings_.contact_merit_milli || window_.guard_hit();  // Z-: free space
  status_.in_contact = contact;
  if (contact && !status_.chamfer_decided) {
    status_.chamfered = rules_->chamfered(m.pattern);
    status_.chamfer_decided = true;
  }
  const MotionPrimitive named = rules_->classify(m.pattern, status_.chamfered);
  if (!is_valid_primitive(static_cast<std::uint8_t>(named))) {
    ++status_.acquisition_misses;
    return;
  }
  if (named != intended) ++status_.acquisition_mismatches;
  if (ok(sink_->store(m.pattern, named, KnowledgeOrigin::kAcquired))) {
    ++status_.acquired_pairs;
  } else {
    ++status_.learn_refused;
  }
}

void NeuralNetworkController::acquisition_apply(const AcquisitionCommand& c, std::uint64_t now_us) {
  switch (c.kind) {
    case AcquisitionCommand::Kind::kMeasure: begin_measurement(); return;
    case AcquisitionCommand::Kind::kMotion: issue_motion(c.primitive, c.amount, c.purpose, now_us); return;
    case AcquisitionCommand::Kind::kFinished: finish(Mode::kAcquisition); return;
    case AcquisitionCommand::Kind::kNoContact: trip(Fault::kNoContact, Mode::kFault); return;
  }
}

}  // namespace ftskill::skill
