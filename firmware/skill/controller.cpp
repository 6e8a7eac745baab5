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

const char* to_string(FaultCode c) {
  switch (c) {
    case FaultCode::kNone: return "none";
    case FaultCode::kForceLimit: return "force-limit";
    case FaultCode::kTorqueLimit: return "torque-limit";
    case FaultCode::kMeritLimit: return "merit-limit";
    case FaultCode::kSensorFault: return "sensor-fault";
    case FaultCode::kHeartbeatLost: return "heartbeat-lost";
    case FaultCode::kMotionTimeout: return "motion-timeout";
    case FaultCode::kMotionRejected: return "motion-rejected";
    case FaultCode::kNoContact: return "no-contact";
    case FaultCode::kAcquisitionTimeout: return "acquisition-timeout";
    case FaultCode::kNoPrediction: return "no-prediction";
    case FaultCode::kMotionBudget: return "motion-budget";
    case FaultCode::kLinkFault: return "link-fault";
    case FaultCode::kContract: return "contract";
  }
  return "unknown";
}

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

const char* to_string(Zone z) {
  switch (z) {
    case Zone::kNone: return "none";
    case Zone::kLearning: return "learning";
    case Zone::kRecall: return "recall";
    case Zone::kErrorRecovery: return "error-recovery";
  }
  return "unknown";
}

SelectionDecision select_pattern_motion(const SelectionInput& in, const ControllerSettings& s) {
  if (in.merit_before_milli >= s.merit_limit_milli || in.merit_after_milli >= s.merit_limit_milli) {
    return {Zone::kErrorRecovery, false};
  }
  // seed 000 Eq. (1): F_after < 0.1 x F_before, as F_after x 1000 < ratio_permille x F_before.
  const std::uint64_t after = static_cast<std::uint64_t>(in.merit_after_milli) * 1000u;
  const std::uint64_t before = static_cast<std::uint64_t>(in.merit_before_milli) * s.learn_ratio_permille;
  if (!(after < before)) return {Zone::kRecall, false};
  // §3.2.1: never learn along the insertion direction, nor from free space, nor below the minimum
  // force value at which on-line learning starts.
  const bool learn = s.online_learning && is_valid_primitive(static_cast<std::uint8_t>(in.motion)) &&
                     !is_along_z(in.motion) && in.merit_before_milli >= s.contact_merit_milli &&
                     in.merit_before_milli >= s.learn_min_merit_milli;
  return {Zone::kLearning, learn};
}

MotionPrimitive primitive_from_vector(const Unorm v[6]) {
  constexpr Unorm kLow = kUnormOne / 4;
  constexpr Unorm kHigh = kUnormOne - kUnormOne / 4;
  std::int8_t d[6];
  for (int i = 0; i < 6; ++i) d[i] = v[i] < kLow ? -1 : (v[i] > kHigh ? 1 : 0);
  for (int k = 0; k < kMotionPrimitiveCount; ++k) {
    const auto m = static_cast<MotionPrimitive>(k);
    const MotionDirection md = motion_direction(m);
    bool same = true;
    for (int i = 0; i < 6; ++i) same = same && md.axis[i] == d[i];
    if (same) return m;
  }
  return MotionPrimitive::kNone;
}

MotionPrimitive opposite(MotionPrimitive m) {
  switch (m) {
    case MotionPrimitive::kXPlus: return MotionPrimitive::kXMinus;
    case MotionPrimitive::kXMinus: return MotionPrimitive::kXPlus;
    case MotionPrimitive::kYPlus: return MotionPrimitive::kYMinus;
    case MotionPrimitive::kYMinus: return MotionPrimitive::kYPlus;
    case MotionPrimitive::kZPlus: return MotionPrimitive::kZMinus;
    case MotionPrimitive::kZMinus: return MotionPrimitive::kZPlus;
    case MotionPrimitive::kRzPlus: return MotionPrimitive::kRzMinus;
    case MotionPrimitive::kRzMinus: return MotionPrimitive::kRzPlus;
    case MotionPrimitive::kXPlusYPlus: return MotionPrimitive::kXMinusYMinus;
    case MotionPrimitive::kXPlusYMinus: return MotionPrimitive::kXMinusYPlus;
    case MotionPrimitive::kXMinusYPlus: return MotionPrimitive::kXPlusYMinus;
    case MotionPrimitive::kXMinusYMinus: return MotionPrimitive::kXPlusYPlus;
    case MotionPrimitive::kNone: break;
  }
  return MotionPrimitive::kNone;
}

NeuralNetworkController::NeuralNetworkController(const ControllerSettings& settings, const Network& network,
                                                 const RuleBook& rules, const KnowledgeSink& sink)
    : settings_(settings), network_(network), rules_(rules), sink_(sink) {
  FTSKILL_EXPECT(settings.average_samples >= 1 && settings.average_samples <= kMaxAverageSamples);
  FTSKILL_EXPECT(settings.learn_ratio_permille >= 1 && settings.learn_ratio_permille <= 1000);
  FTSKILL_EXPECT(settings.insertion_step_um > 0 && settings.alignment_step_um > 0 && settings.alignment_step_mdeg > 0);
  FTSKILL_EXPECT(network.predict != nullptr && network.learn != nullptr);
  FTSKILL_EXPECT(rules.classify != nullptr && rules.chamfered != nullptr);
  FTSKILL_EXPECT(sink.store != nullptr);
}

void NeuralNetworkController::push(const Action& a) {
  // At most three actions per call and the caller drains after every call (see the header).
  FTSKILL_EXPECT(out_count_ < kOutboxCapacity);
  outbox_[(out_head_ + out_count_) % kOutboxCapacity] = a;
  ++out_count_;
}

bool NeuralNetworkController::take_action(Action& out) {
  if (out_count_ == 0) return false;
  out = outbox_[out_head_];
  out_head_ = (out_head_ + 1) % kOutboxCapacity;
  --out_count_;
  return true;
}

void NeuralNetworkController::issue_motion(MotionPrimitive m, std::int32_t amount, MotionPurpose purpose,
                                           std::uint64_t now_us) {
  ++sequence_;
  Action a;
  a.kind = ActionKind::kMotion;
  a.sequence = sequence_;
  a.primitive = m;
  a.amount = amount;
  a.purpose = purpose;
  push(a);
  phase_ = Phase::kAwaitAck;
  motion_sent_us_ = now_us;
  in_flight_purpose_ = purpose;
  window_guard_hit_ = false;
  status_.motion_in_flight = true;
  if (status_.mode == Mode::kAcquisition) ++status_.acquisition_motions;
}

void NeuralNetworkController::trip(FaultCode code, Mode next, std::uint64_t) {
  Action stop;
  stop.kind = ActionKind::kStop;
  stop.fault = code;
  push(stop);
  Action fault;
  fault.kind = ActionKind::kFault;
  fault.fault = code;
  push(fault);
  if (pending_ || phase_ == Phase::kMeasure) ++status_.discarded_windows;
  if (next == Mode::kErrorRecovery) {
    resume_insertion_ = status_.mode == Mode::kInsertion;
  }
  pending_ = false;
  phase_ = Phase::kMeasure;
  status_.motion_in_flight = false;
  status_.fault = code;
  status_.mode = next;
  if (next == Mode::kErrorRecovery) status_.last_zone = Zone::kErrorRecovery;
}

bool NeuralNetworkController::safety_check(const Percept& p) {
  if (!p.sensor_ok) {
    trip(FaultCode::kSensorFault, Mode::kFault, p.time_us);
    return false;
  }
  if (magnitude_squared(p.force_mN) >= limit_squared(settings_.force_limit_mN)) {
    trip(FaultCode::kForceLimit, Mode::kErrorRecovery, p.time_us);
    return false;
  }
  if (magnitude_squared(p.moment_mNm) >= limit_squared(settings_.torque_limit_mNm)) {
    trip(FaultCode::kTorqueLimit, Mode::kErrorRecovery, p.time_us);
    return false;
  }
  if (p.merit_milli >= settings_.merit_limit_milli) {
    trip(FaultCode::kMeritLimit, Mode::kErrorRecovery, p.time_us);
    return false;
  }
  return true;
}

void NeuralNetworkController::begin_measurement() {
  phase_ = Phase::kMeasure;
  skip_left_ = settings_.settle_samples;
  averaged_ = 0;
  for (std::uint32_t& s : sum_) s = 0;
  merit_sum_ = 0;
  mz_sum_ = 0;
}

bool NeuralNetworkController::accumulate(const Percept& p) {
  if (skip_left_ > 0) {
    --skip_left_;
    return false;
  }
  for (int i = 0; i < 6; ++i) sum_[i] += p.pattern.v[i];
  merit_sum_ += p.merit_milli;
  mz_sum_ += p.moment_mNm[2];
  ++averaged_;
  if (averaged_ < settings_.average_samples) return false;
  const std::uint32_t n = averaged_;
  for (int i = 0; i < 6; ++i) measured_.v[i] = static_cast<Unorm>((sum_[i] + n / 2) / n);
  measured_merit_ = static_cast<std::uint32_t>((merit_sum_ + n / 2) / n);
  measured_mz_ = static_cast<std::int32_t>(mz_sum_ / static_cast<std::int64_t>(n));
  return true;
}

Status NeuralNetworkController::start_insertion(std::uint64_t, const InsertionRequest& request) {
  if (status_.mode != Mode::kIdle && status_.mode != Mode::kDone) return Status::kRefused;
  status_.end_z_minus_motions =
      request.end_z_minus_motions != 0 ? request.end_z_minus_motions : settings_.end_z_minus_motions;
  status_.chamfer_decided = request.rules != RuleChoice::kDetect;
  if (status_.chamfer_decided) status_.chamfered = request.rules == RuleChoice::kChamfered;
  status_.mode = Mode::kInsertion;
  status_.z_minus_motions = 0;
  status_.z_minus_progress = 0;
  depth_um_ = 0;
  z_blocked_ = false;
  pressed_um_ = 0;
  status_.alignment_motions = 0;
  status_.motions = 0;
  status_.recurrences = 0;
  status_.press_take_backs = 0;
  status_.patterns_learned = 0;
  z_check_ = false;
  for (std::int32_t& a : pose_) a = 0;
  visited_count_ = 0;
  visited_next_ = 0;
  last_rotation_ = MotionPrimitive::kNone;
  last_motion_ = MotionPrimitive::kNone;
  rotation_run_ = MotionPrimitive::kNone;
  rim_active_ = false;
  status_.last_zone = Zone::kNone;
  status_.in_contact = false;
  pending_ = false;
  begin_measurement();
  return Status::kOk;
}

Status NeuralNetworkController::start_acquisition(std::uint64_t now_us, const AcquisitionSettings& a) {
  if (status_.mode != Mode::kIdle && status_.mode != Mode::kDone) return Status::kRefused;
  if (a.offset_um <= 0 || a.offset_mdeg <= 0 || a.descent_step_um <= 0 || a.max_descent_steps == 0 ||
      a.record_merit_milli == 0 || a.guard_merit_milli < a.record_merit_milli) {
    return Status::kInvalidArgument;
  }
  acq_ = a;
  status_.mode = Mode::kAcquisition;
  status_.acquisition_index = 0;
  status_.acquired_pairs = 0;
  status_.acquisition_misses = 0;
  status_.acquisition_mismatches = 0;
  status_.acquisition_motions = 0;
  status_.chamfer_decided = false;
  status_.in_contact = false;
  pending_ = false;
  acq_started_us_ = now_us;
  acquisition_begin_primitive(now_us);
  return Status::kOk;
}

Status NeuralNetworkController::reposition_done(std::uint64_t) {
  if (status_.mode != Mode::kErrorRecovery) return Status::kRefused;
  status_.fault = FaultCode::kNone;
  if (resume_insertion_) {
    status_.mode = Mode::kInsertion;
    pending_ = false;
    z_check_ = false;  // the arm was repositioned: the interrupted Z- is not judged
    rim_active_ = false;
    pressed_um_ = 0;
    visited_count_ = 0;
    begin_measurement();
  } else {
    status_.mode = Mode::kIdle;  // an interrupted acquisition is not resumed: it starts again
  }
  return Status::kOk;
}

Status NeuralNetworkController::clear_fault(std::uint64_t) {
  if (status_.mode != Mode::kFault && status_.mode != Mode::kErrorRecovery) return Status::kRefused;
  status_.mode = Mode::kIdle;
  status_.fault = FaultCode::kNone;
  pending_ = false;
  phase_ = Phase::kMeasure;
  return Status::kOk;
}

void NeuralNetworkController::stop(std::uint64_t) {
  if (status_.mode == Mode::kFault) return;
  if (status_.mode == Mode::kInsertion || status_.mode == Mode::kAcquisition) {
    Action a;
    a.kind = ActionKind::kStop;
    push(a);
  }
  status_.mode = Mode::kIdle;
  status_.motion_in_flight = false;
  pending_ = false;
  phase_ = Phase::kMeasure;
}

void NeuralNetworkController::on_motion_ack(std::uint16_t sequence, bool accepted, std::uint64_t now_us) {
  const bool moving = status_.mode == Mode::kInsertion || status_.mode == Mode::kAcquisition;
  if (!moving || phase_ != Phase::kAwaitAck || sequence != sequence_) {
    ++status_.stale_acks;
    return;
  }
  if (!accepted) {
    trip(FaultCode::kMotionRejected, Mode::kFault, now_us);
    return;
  }
  status_.motion_in_flight = false;
  begin_measurement();
}

void NeuralNetworkController::on_fault(FaultCode code, std::uint64_t now_us) {
  if (status_.mode == Mode::kFault || code == FaultCode::kNone) return;
  const bool limit = code == FaultCode::kForceLimit || code == FaultCode::kTorqueLimit || code == FaultCode::kMeritLimit;
  if (limit && status_.mode == Mode::kErrorRecovery) return;
  trip(code, limit ? Mode::kErrorRecovery : Mode::kFault, now_us);
}

void NeuralNetworkController::on_tick(std::uint64_t now_us) {
  const bool moving = status_.mode == Mode::kInsertion || status_.mode == Mode::kAcquisition;
  if (!moving) return;
  if (phase_ == Phase::kAwaitAck && now_us - motion_sent_us_ > settings_.motion_timeout_us) {
    trip(FaultCode::kMotionTimeout, Mode::kFault, now_us);
    return;
  }
  if (status_.mode == Mode::kAcquisition && now_us - acq_started_us_ > acq_.timeout_us) {
    trip(FaultCode::kAcquisitionTimeout, Mode::kFault, now_us);
  }
}

void NeuralNetworkController::on_percept(const Percept& p) {
  if (status_.mode == Mode::kFault || status_.mode == Mode::kErrorRecovery) return;
  if (!safety_check(p)) return;
  on_tick(p.time_us);
  if (status_.mode != Mode::kInsertion && status_.mode != Mode::kAcquisition) return;
  if (status_.mode == Mode::kAcquisition && p.merit_milli >= acq_.guard_merit_milli) window_guard_hit_ = true;
  if (phase_ != Phase::kMeasure) return;
  if (!accumulate(p)) return;
  if (status_.mode == Mode::kInsertion) {
    insertion_decide(p.time_us);
  } else {
    acquisition_decide(p.time_us);
  }
}

void NeuralNetworkController::finish(Mode behaviour) {
  Action a;
  a.kind = ActionKind::kFinished;
  a.mode = behaviour;
  push(a);
  if (behaviour == Mode::kInsertion) ++status_.insertions_completed;
  status_.mode = Mode::kDone;
  status_.motion_in_flight = false;
  pending_ = false;
}

// seed 000 Fig. 3, one pass per settled measurement.
void NeuralNetworkController::insertion_decide(std::uint64_t now_us) {
  const bool contact = measured_merit_ >= settings_.contact_merit_milli;
  status_.in_contact = contact;

  if (pending_) {
    const SelectionDecision d =
        select_pattern_motion({pending_before_, measured_merit_, pending_motion_}, settings_);
    status_.last_zone = d.zone;
    if (d.learn && !pending_searched_) {
      if (ok(network_.learn(network_.context, pending_pattern_, pending_motion_))) {
        ++status_.patterns_learned;
        ++status_.patterns_learned_total;
        if (!ok(sink_.store(sink_.context, pending_pattern_, pending_motion_, KnowledgeOrigin::kEnhanced))) {
          ++status_.learn_refused;  // the network learned; the EKB store is full
        }
        Action a;
        a.kind = ActionKind::kLearned;
        a.primitive = pending_motion_;
        push(a);
      } else {
        ++status_.learn_refused;
      }
    }
    pending_ = false;
  }

  count_z_progress(contact);
  // A rotation after which |Mz| grew by more than rotation_block_mNm did not turn the peg: the
  // servo wound up against a jam. The same rotation is not made again straight away.
  rotation_blocked_ = MotionPrimitive::kNone;
  if (is_rotation(last_motion_) && contact) {
    const std::int32_t before = mz_before_ < 0 ? -mz_before_ : mz_before_;
    const std::int32_t after = measured_mz_ < 0 ? -measured_mz_ : measured_mz_;
    if (after > before + settings_.rotation_block_mNm) rotation_blocked_ = last_motion_;
  }
  if (depth_um_ >= static_cast<std::int32_t>(status_.end_z_minus_motions) * settings_.insertion_step_um) {
    finish(Mode::kInsertion);
    return;
  }
  if (status_.motions >= settings_.max_insertion_motions) {
    trip(FaultCode::kMotionBudget, Mode::kFault, now_us);
    return;
  }
  if (!contact && take_back_press(now_us)) return;
  if (!contact) {
    // Free space: descend; nothing to evaluate afterwards (§3.2.1: no learning in free space).
    ++status_.z_minus_motions;
    ++status_.motions;
    z_check_ = true;
    z_before_ = measured_merit_;
    remember_pose();  // a contact that sends the peg back up here is a recurrence
    step_pose(MotionPrimitive::kZMinus, pose_);
    last_motion_ = MotionPrimitive::kZMinus;
    issue_motion(MotionPrimitive::kZMinus, settings_.insertion_step_um, MotionPurpose::kInsertion, now_us);
    return;
  }

  if (!status_.chamfer_decided) {
    status_.chamfered = rules_.chamfered(rules_.context, measured_);
    status_.chamfer_decided = true;
  }
  MotionPrimitive m = network_.predict(network_.context, measured_);
  ++status_.recalls;
  if (m == MotionPrimitive::kNone && settings_.fuzzy_fallback) {
    m = rules_.classify(rules_.context, measured_, status_.chamfered);
    if (m != MotionPrimitive::kNone) ++status_.fuzzy_fallbacks;
  }
  if (!is_valid_primitive(static_cast<std::uint8_t>(m))) {
    trip(FaultCode::kNoPrediction, Mode::kErrorRecovery, now_us);
    return;
  }
  const MotionPrimitive turned = rim_search(m);
  if (turned != MotionPrimitive::kNone) {
    remember_pose();
    if (turned != m) ++status_.recurrences;
    m = turned;
  } else {
    m = avoid_recurrence(m);
  }
  step_pose(m, pose_);
  last_motion_ = m;
  mz_before_ = measured_mz_;
  if (m == MotionPrimitive::kZPlus) {
    // A Z+ takes back part of the depth the counted Z- made (seed §4.3: 140 Z- motions are
    // three-quarter depth, so what the peg was lifted has to be made again).
    depth_um_ = depth_um_ > settings_.alignment_step_um ? depth_um_ - settings_.alignment_step_um : 0;
    status_.z_minus_progress = static_cast<std::uint16_t>(depth_um_ / settings_.insertion_step_um);
    pressed_um_ = pressed_um_ > settings_.alignment_step_um ? pressed_um_ - settings_.alignment_step_um : 0;
  }
  std::int32_t amount = settings_.alignment_step_um;
  MotionPurpose purpose = MotionPurpose::kAlignment;
  if (m == MotionPrimitive::kZMinus) {
    amount = settings_.insertion_step_um;
    purpose = MotionPurpose::kInsertion;
    ++status_.z_minus_motions;
    z_check_ = true;
    z_before_ = measured_merit_;
  } else {
    if (is_rotation(m)) {
      amount = settings_.alignment_step_mdeg;
      last_rotation_ = m;
    }
    ++status_.alignment_motions;
  }
  ++status_.motions;
  pending_ = true;
  pending_pattern_ = measured_;
  pending_motion_ = m;
  pending_before_ = measured_merit_;
  pending_searched_ = rim_active_;
  issue_motion(m, amount, purpose, now_us);
}

// The Z- issued before this measurement moved the peg when the contact did not firm up behind it.
void NeuralNetworkController::count_z_progress(bool contact) {
  if (!z_check_) {
    z_blocked_ = false;
    return;
  }
  z_check_ = false;
  const bool moved = !contact || static_cast<std::uint64_t>(measured_merit_) <
                                     static_cast<std::uint64_t>(z_before_) + settings_.z_progress_merit_milli;
  z_blocked_ = !moved;
  if (!moved) {
    // The parts absorbed the step: the commanded height is now that much below the contact.
    // Bounded by the steps of the insertion (max_insertion_motions x insertion_step_um).
    pressed_um_ += settings_.insertion_step_um;
    return;
  }
  pressed_um_ = 0;  // the peg followed the command down
  rotation_run_ = MotionPrimitive::kNone;
  rim_active_ = false;
  depth_um_ += settings_.insertion_step_um;
  status_.z_minus_progress = static_cast<std::uint16_t>(depth_um_ / settings_.insertion_step_um);
  visited_count_ = 0;  // the peg went deeper: a new situation, earlier poses are not recurrences
  visited_next_ = 0;
}

// A free-space measurement of a chamferless insertion while the commanded height is below the
// contact it left (ControllerSettings::rim_take_back): lift by the pressed depth instead of the Z-.
// true when that motion went out. O(1).
bool NeuralNetworkController::take_back_press(std::uint64_t now_us) {
  if (!settings_.rim_take_back || !settings_.rim_search || !status_.chamfer_decided || status_.chamfered ||
      pressed_um_ <= 0) {
    return false;
  }
  const std::int32_t lift = pressed_um_;
  pressed_um_ = 0;
  rim_active_ = false;
  remember_pose();
  pose_[2] += lift;
  last_motion_ = MotionPrimitive::kZPlus;
  mz_before_ = measured_mz_;
  ++status_.alignment_motions;
  ++status_.motions;
  ++status_.press_take_backs;
  issue_motion(MotionPrimitive::kZPlus, lift, MotionPurpose::kAlignment, now_us);
  return true;
}

// The rim search of a chamferless contact (ControllerSettings::rim_search): the rotation step to
// make instead of m, or kNone when no search is under way. O(1).
MotionPrimitive NeuralNetworkController::rim_search(MotionPrimitive m) {
  if (!settings_.rim_search || status_.chamfered) {
    rim_active_ = false;
    return MotionPrimitive::kNone;
  }
  if (z_blocked_) {
    if (!rim_active_) {
      rim_active_ = true;
      rim_reversed_ = false;
      rim_origin_mdeg_ = pose_[3];
      rim_dir_ = last_rotation_ == MotionPrimitive::kRzPlus ? MotionPrimitive::kRzPlus : MotionPrimitive::kRzMinus;
    }
    rim_merit_ = measured_merit_;
  }
  if (!rim_active_) return MotionPrimitive::kNone;
  if (static_cast<std::uint64_t>(measured_merit_) + settings_.rim_release_milli < rim_merit_) {
    rim_active_ = false;  // the press let go: the peg started into the hole
    return MotionPrimitive::kNone;
  }
  (void)m;
  const auto level = [this](int i) {
    const std::int32_t v = static_cast<std::int32_t>(measured_.v[i]) - static_cast<std::int32_t>(kUnormHalf);
    return (v < 0 ? -v : v) <= static_cast<std::int32_t>(settings_.rim_overhang);
  };
  if (!level(3) || !level(4)) return MotionPrimitive::kNone;  // it overhangs: translate first
  const auto room = [this](MotionPrimitive dir) {
    const std::int32_t next = pose_[3] + (dir == MotionPrimitive::kRzPlus ? 1 : -1) * settings_.alignment_step_mdeg;
    const std::int32_t from_origin = next - rim_origin_mdeg_;
    const std::int32_t from_start = next < 0 ? -next : next;
    return (from_origin < 0 ? -from_origin : from_origin) <= settings_.rim_search_span_mdeg &&
           from_start <= settings_.max_recovery_rotation_mdeg;
  };
  if (!room(rim_dir_)) {
    if (rim_reversed_) {
      rim_active_ = false;  // both sweeps made: the network decides again
      return MotionPrimitive::kNone;
    }
    rim_reversed_ = true;
    rim_dir_ = opposite(rim_dir_);
    if (!room(rim_dir_)) {
      rim_active_ = false;
      return MotionPrimitive::kNone;
    }
  }
  return rim_dir_;
}

bool NeuralNetworkController::visited(MotionPrimitive m) const {
  std::int32_t next[4];
  step_pose(m, next);
  for (std::size_t i = 0; i < visited_count_; ++i) {
    if (visited_[i][0] == next[0] && visited_[i][1] == next[1] && visited_[i][2] == next[2] &&
        visited_[i][3] == next[3]) {
      return true;
    }
  }
  return false;
}

// Remembers the pose of this contact decision; a motion back to a remembered pose is replaced by
// the first candidate that leads somewhere new (see ControllerSettings::rotate_on_recurrence).
// O(candidates x kRecurrenceWindow).
MotionPrimitive NeuralNetworkController::avoid_recurrence(MotionPrimitive m) {
  // A Z- right after one the parts absorbed would only press harder: treated as a recurrence.
  const bool recurring = settings_.rotate_on_recurrence &&
                         (visited(m) || (m == MotionPrimitive::kZMinus && z_blocked_) || m == rotation_blocked_);
  // The sign of a component of the measured pattern, outside the dead band around zero.
  const auto sign = [this](int i) {
    const std::int32_t v = static_cast<std::int32_t>(measured_.v[i]) - static_cast<std::int32_t>(kUnormHalf);
    const std::int32_t band = static_cast<std::int32_t>(settings_.rotation_deadband);
    return v > band ? 1 : (v < -band ? -1 : 0);
  };
  const int smz = sign(5);
  const auto within_bound = [this](MotionPrimitive c) {
    std::int32_t next[4];
    step_pose(c, next);
    return (next[3] < 0 ? -next[3] : next[3]) <= settings_.max_recovery_rotation_mdeg;
  };
  MotionPrimitive r = m;
  // A rotation jam, once found, is turned out first: while Mz keeps the sign that asked for the
  // rotation, a recalled translation is another step of that rotation (the lateral forces of the
  // jam would only send the peg back and forth again).
  const bool run_on = rotation_run_ != MotionPrimitive::kNone && rotation_run_ != rotation_blocked_ &&
                      !is_rotation(m) && !is_along_z(m) &&
                      smz == (rotation_run_ == MotionPrimitive::kRzPlus ? 1 : -1) && within_bound(rotation_run_);
  if (!run_on) rotation_run_ = MotionPrimitive::kNone;
  if (run_on) {
    r = rotation_run_;
  } else if (recurring) {
    const int sx = sign(0), sy = sign(1);
    // Along the measured lateral force (the GVN-PKB's and the rules' "move along a force").
    MotionPrimitive lateral = MotionPrimitive::kNone;
    if (sx > 0) {
      lateral = sy > 0 ? MotionPrimitive::kXPlusYPlus : (sy < 0 ? MotionPrimitive::kXPlusYMinus : MotionPrimitive::kXPlus);
    } else if (sx < 0) {
      lateral = sy > 0 ? MotionPrimitive::kXMinusYPlus : (sy < 0 ? MotionPrimitive::kXMinusYMinus : MotionPrimitive::kXMinus);
    } else if (sy != 0) {
      lateral = sy > 0 ? MotionPrimitive::kYPlus : MotionPrimitive::kYMinus;
    }
    MotionPrimitive by_mz = last_rotation_ == MotionPrimitive::kRzPlus ? MotionPrimitive::kRzPlus : MotionPrimitive::kRzMinus;
    if (smz != 0) by_mz = smz > 0 ? MotionPrimitive::kRzPlus : MotionPrimitive::kRzMinus;
    // Candidates, best first: the rotation Mz asks for (the jam the lateral forces hide), the
    // translation along the lateral force, the other rotation, then the translations in the
    // seed's order. The first that leads to a pose not in the window goes out.
    MotionPrimitive candidates[3 + 8] = {by_mz, lateral, opposite(by_mz),
                                         MotionPrimitive::kXPlus, MotionPrimitive::kXMinus,
                                         MotionPrimitive::kYPlus, MotionPrimitive::kYMinus,
                                         MotionPrimitive::kXPlusYPlus, MotionPrimitive::kXPlusYMinus,
                                         MotionPrimitive::kXMinusYPlus, MotionPrimitive::kXMinusYMinus};
    if (smz == 0 && lateral != MotionPrimitive::kNone) {  // no Mz: the lateral force first
      candidates[0] = lateral;
      candidates[1] = by_mz;
    }
    // The rotation a clear Mz asks for may go back to a remembered pose (it undoes a rotation made
    // against Mz), but not straight back: Mz that flips with every step is no rotation jam.
    const MotionPrimitive asked = smz != 0 && opposite(by_mz) != last_motion_ ? by_mz : MotionPrimitive::kNone;
    for (MotionPrimitive c : candidates) {
      if (is_rotation(c) && (!within_bound(c) || c == rotation_blocked_)) continue;  // bounded, not into a jam
      if (c != MotionPrimitive::kNone && c != m && (c == asked || !visited(c))) {
        r = c;
        break;
      }
    }
    if (r == asked && settings_.rotation_runs) rotation_run_ = r;
  }
  remember_pose();
  if (r != m) ++status_.recurrences;
  return r;
}

void NeuralNetworkController::remember_pose() {
  for (int k = 0; k < 4; ++k) visited_[visited_next_][k] = pose_[k];
  visited_next_ = (visited_next_ + 1) % kRecurrenceWindow;
  if (visited_count_ < kRecurrenceWindow) ++visited_count_;
}

// The commanded pose after motion m from pose_ (um, um, um, mdeg).
void NeuralNetworkController::step_pose(MotionPrimitive m, std::int32_t out[4]) const {
  const MotionDirection d = motion_direction(m);
  const std::int32_t t = m == MotionPrimitive::kZMinus ? settings_.insertion_step_um : settings_.alignment_step_um;
  out[0] = pose_[0] + d.axis[0] * t;
  out[1] = pose_[1] + d.axis[1] * t;
  out[2] = pose_[2] + d.axis[2] * t;
  out[3] = pose_[3] + d.axis[5] * settings_.alignment_step_mdeg;
}

void NeuralNetworkController::acquisition_begin_primitive(std::uint64_t now_us) {
  if (status_.acquisition_index >= kMotionPrimitiveCount) {
    finish(Mode::kAcquisition);
    return;
  }
  const auto p = static_cast<MotionPrimitive>(status_.acquisition_index);
  descent_steps_ = 0;
  offset_made_ = false;
  if (p == MotionPrimitive::kZMinus) {
    // The Z- pair is the free-space pattern: nothing pushes, keep going down.
    acq_step_ = AcqStep::kFreeSpace;
    begin_measurement();
    return;
  }
  if (p == MotionPrimitive::kZPlus) {
    // Straight down at the centre until the parts press along Z.
    acq_step_ = AcqStep::kDescend;
    begin_measurement();
    return;
  }
  acq_step_ = AcqStep::kOffset;
  offset_made_ = true;
  issue_motion(opposite(p), is_rotation(p) ? acq_.offset_mdeg : acq_.offset_um, MotionPurpose::kAcquisitionOffset,
               now_us);
}

void NeuralNetworkController::acquisition_record() {
  const auto intended = static_cast<MotionPrimitive>(status_.acquisition_index);
  const bool contact = measured_merit_ >= settings_.contact_merit_milli || window_guard_hit_;  // Z-: free space
  status_.in_contact = contact;
  if (contact && !status_.chamfer_decided) {
    status_.chamfered = rules_.chamfered(rules_.context, measured_);
    status_.chamfer_decided = true;
  }
  const MotionPrimitive named = rules_.classify(rules_.context, measured_, status_.chamfered);
  if (!is_valid_primitive(static_cast<std::uint8_t>(named))) {
    ++status_.acquisition_misses;
    return;
  }
  if (named != intended) ++status_.acquisition_mismatches;
  if (ok(sink_.store(sink_.context, measured_, named, KnowledgeOrigin::kAcquired))) {
    ++status_.acquired_pairs;
  } else {
    ++status_.learn_refused;
  }
}

void NeuralNetworkController::acquisition_decide(std::uint64_t now_us) {
  if (now_us - acq_started_us_ > acq_.timeout_us) {
    trip(FaultCode::kAcquisitionTimeout, Mode::kFault, now_us);
    return;
  }
  switch (acq_step_) {
    case AcqStep::kFreeSpace:
      acquisition_record();
      ++status_.acquisition_index;
      acquisition_begin_primitive(now_us);
      return;
    case AcqStep::kOffset:
      acq_step_ = AcqStep::kDescend;
      [[fallthrough]];
    case AcqStep::kDescend: {
      const bool contact = measured_merit_ >= acq_.record_merit_milli || window_guard_hit_;
      if (!contact) {
        if (descent_steps_ >= acq_.max_descent_steps) {
          trip(FaultCode::kNoContact, Mode::kFault, now_us);
          return;
        }
        ++descent_steps_;
        issue_motion(MotionPrimitive::kZMinus, acq_.descent_step_um, MotionPurpose::kAcquisitionDescent, now_us);
        return;
      }
      acquisition_record();
      acq_step_ = AcqStep::kRetreat;
      if (descent_steps_ > 0) {
        issue_motion(MotionPrimitive::kZPlus, static_cast<std::int32_t>(descent_steps_) * acq_.descent_step_um,
                     MotionPurpose::kAcquisitionRetreat, now_us);
        return;
      }
    }
      [[fallthrough]];
    case AcqStep::kRetreat:
      acq_step_ = AcqStep::kReturn;
      if (offset_made_) {
        const auto p = static_cast<MotionPrimitive>(status_.acquisition_index);
        issue_motion(p, is_rotation(p) ? acq_.offset_mdeg : acq_.offset_um, MotionPurpose::kAcquisitionReturn, now_us);
        return;
      }
      [[fallthrough]];
    case AcqStep::kReturn:
      status_.in_contact = false;
      ++status_.acquisition_index;
      acquisition_begin_primitive(now_us);
      return;
  }
}

Status pretrain(const Network& network, bool (*pair_at)(void*, std::size_t, Pattern&, MotionPrimitive&), void* context,
                std::uint8_t epochs, PretrainReport& report) {
  FTSKILL_EXPECT(network.learn != nullptr && pair_at != nullptr);
  for (std::uint8_t e = 0; e < epochs; ++e) {
    Pattern p;
    MotionPrimitive m = MotionPrimitive::kNone;
    for (std::size_t i = 0; pair_at(context, i, p, m); ++i) {
      if (!is_valid_primitive(static_cast<std::uint8_t>(m))) {
        ++report.skipped;
        continue;
      }
      const Status s = network.learn(network.context, p, m);
      if (!ok(s)) return s;
      ++report.learned;
    }
  }
  return Status::kOk;
}

}  // namespace ftskill::skill
