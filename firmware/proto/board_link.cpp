#include "proto/board_link.hpp"

#include "core/contract.hpp"

namespace ftskill::proto {

BoardLink::BoardLink(CanBus& bus, const BoardLinkConfig& config)
    : bus_(bus),
      config_(config),
      command_check_(config.max_counter_delta, config.counter_sync_frames),
      pose_checks_{E2eCounterCheck(config.max_counter_delta, config.counter_sync_frames),
                   E2eCounterCheck(config.max_counter_delta, config.counter_sync_frames),
                   E2eCounterCheck(config.max_counter_delta, config.counter_sync_frames)} {
  FTSKILL_EXPECT(valid_node_id(config.node_id));
  FTSKILL_EXPECT(config.max_counter_delta >= 1 && config.max_counter_delta <= 14);
  FTSKILL_EXPECT(config.counter_sync_frames >= 1);
}

void BoardLink::poll(std::uint64_t now_us) {
  if (!started_) {
    started_ = true;
    start_us_ = now_us;
    next_board_heartbeat_us_ = now_us;
  }
  watch_bus_off(now_us);
  receive_frames(now_us);
  supervise_heartbeat(now_us);
  supervise_ack(now_us);
  send_board_heartbeat(now_us);
  transmit(now_us);
}

bool BoardLink::next_event(LinkEvent& out) { return events_.pop(out); }

void BoardLink::emit(const LinkEvent& e) {
  if (!events_.push(e)) ++counters_.events_dropped;
}

LinkEvent BoardLink::event(LinkEventKind kind, std::uint64_t now_us) const {
  LinkEvent e{};
  e.kind = kind;
  e.time_us = now_us;
  return e;
}

Status BoardLink::push(TxClass c, const CanFrame& f) {
  const Status s = queue_.push(c, f);
  if (s != Status::kOk) fault_bits_ |= kFaultBitTxDropped;
  return s;
}

// ---- reception ----------------------------------------------------------------------------------

void BoardLink::receive_frames(std::uint64_t now_us) {
  CanRxFrame rx;
  for (std::uint8_t i = 0; i < config_.max_rx_per_poll && bus_.receive(rx); ++i) handle(rx.frame, now_us);
}

void BoardLink::handle(const CanFrame& f, std::uint64_t now_us) {
  MessageKind kind;
  DecodeResult r = DecodeResult::kUnknownId;
  const std::uint8_t node = config_.node_id;
  if (identify(f.id, node, kind) && info(kind).direction == Direction::kRobotToBoard) {
    switch (kind) {
      case MessageKind::kRobotCommand: {
        RobotCommand c{};
        r = decode(f, node, c);
        if (r != DecodeResult::kOk) break;
        if (!counter_accepted(command_check_, c.counter)) return;
        if (c.command == RobotCommandCode::kStop) {
          stop_with_fault(StopReason::kRobotCommand, FaultCode::kNone, 0);
        } else if (heartbeat_alive_ && !bus_off_ &&
                   (c.command == RobotCommandCode::kAcquireKnowledgeBase || c.command == RobotCommandCode::kInsert ||
                    c.command == RobotCommandCode::kMonitor || c.command == RobotCommandCode::kRepositionDone)) {
          inhibited_ = false;
        }
        LinkEvent e = event(LinkEventKind::kCommand, now_us);
        e.command = c;
        emit(e);
        break;
      }
      case MessageKind::kRobotMotionAck: {
        RobotMotionAck a{};
        r = decode(f, node, a);
        if (r != DecodeResult::kOk) break;
        if (!outstanding_.active || !outstanding_.on_bus || a.sequence != outstanding_.motion.sequence) {
          ++counters_.rx_unexpected_ack;
          break;  // accepted as a frame, ignored as an ack
        }
        outstanding_.active = false;
        LinkEvent e = event(a.result == AckResult::kDone ? LinkEventKind::kMotionAcked : LinkEventKind::kMotionFailed,
                            now_us);
        e.ack = a;
        e.sequence = a.sequence;
        if (a.result == AckResult::kFailed) {
          fault_bits_ |= kFaultBitMotionFailed;
          stop_with_fault(StopReason::kFault, FaultCode::kMotionFailed, a.sequence);
        }
        emit(e);
        break;
      }
      case MessageKind::kRobotToolOrientation: {
        LinkEvent e = event(LinkEventKind::kToolOrientation, now_us);
        r = decode(f, node, e.orientation);
        if (r == DecodeResult::kOk) emit(e);
        break;
      }
      case MessageKind::kRobotHeartbeat: {
        RobotHeartbeat h{};
        r = decode(f, node, h);
        if (r != DecodeResult::kOk) break;
        last_heartbeat_us_ = now_us;
        if (heartbeat_armed_ && !heartbeat_alive_) emit(event(LinkEventKind::kHeartbeatRestored, now_us));
        heartbeat_armed_ = true;
        heartbeat_alive_ = true;
        if (h.robot_state != robot_state_) {
          robot_state_ = h.robot_state;
          LinkEvent e = event(LinkEventKind::kRobotState, now_us);
          e.robot_state = h.robot_state;
          emit(e);
        }
        break;
      }
      case MessageKind::kRobotPoseXy: {
        RobotPoseXy m{};
        r = decode(f, node, m);
        if (r == DecodeResult::kOk && !take_pose(m, 0, now_us)) return;
        break;
      }
      case MessageKind::kRobotPoseZ: {
        RobotPoseZ m{};
        r = decode(f, node, m);
        if (r == DecodeResult::kOk && !take_pose(m, 1, now_us)) return;
        break;
      }
      case MessageKind::kRobotPoseRotation: {
        RobotPoseRotation m{};
        r = decode(f, node, m);
        if (r == DecodeResult::kOk && !take_pose(m, 2, now_us)) return;
        break;
      }
      case MessageKind::kRobotTransfer: {
        RobotTransfer m{};
        r = decode(f, node, m);
        if (r == DecodeResult::kOk && !transfers_.push(m)) ++counters_.transfer_rx_dropped;
        break;
      }
      default: break;  // board->robot kinds were excluded above
    }
  }
  switch (r) {
    case DecodeResult::kOk: ++counters_.rx_accepted; return;
    case DecodeResult::kUnknownId: ++counters_.rx_unknown_id; break;
    case DecodeResult::kWrongFormat: ++counters_.rx_wrong_format; break;
    case DecodeResult::kWrongLength: ++counters_.rx_wrong_length; break;
    case DecodeResult::kBadCrc: ++counters_.rx_bad_crc; break;
    case DecodeResult::kBadValue: ++counters_.rx_bad_value; break;
  }
  fault_bits_ |= kFaultBitRxRejected;
}

bool BoardLink::counter_accepted(E2eCounterCheck& check, std::uint8_t counter) {
  const CounterVerdict v = check.check(counter);
  if (v == CounterVerdict::kRepeated) {
    ++counters_.rx_repeated_counter;
    fault_bits_ |= kFaultBitRxRejected;
    return false;
  }
  if (v == CounterVerdict::kWrongSequence) {
    ++counters_.rx_wrong_sequence;
    fault_bits_ |= kFaultBitRxRejected;
    return false;
  }
  return true;
}

namespace {
void set_pose_part(RobotPose& p, const RobotPoseXy& m) {
  p.x_um = m.x_um;
  p.y_um = m.y_um;
}
void set_pose_part(RobotPose& p, const RobotPoseZ& m) { p.z_um = m.z_um; }
void set_pose_part(RobotPose& p, const RobotPoseRotation& m) {
  p.roll_cdeg = m.roll_cdeg;
  p.pitch_cdeg = m.pitch_cdeg;
  p.yaw_cdeg = m.yaw_cdeg;
}
}  // namespace

template <typename Pose>
bool BoardLink::take_pose(const Pose& m, std::size_t part, std::uint64_t now_us) {
  if (!counter_accepted(pose_checks_[part], m.counter)) return false;
  PosePart& p = pose_parts_[part];
  if (p.present) ++counters_.pose_frames_unmatched;  // its sample never completed
  p = PosePart{true, m.sample, now_us};
  set_pose_part(pose_, m);
  assemble_pose(now_us);
  return true;
}

void BoardLink::assemble_pose(std::uint64_t now_us) {
  std::uint64_t first = now_us;
  for (const PosePart& p : pose_parts_) {
    if (!p.present || p.sample != pose_parts_[0].sample) return;
    if (p.time_us < first) first = p.time_us;
  }
  if (now_us - first > config_.pose_window_us) return;  // the late frame waits for its own sample's
  for (PosePart& p : pose_parts_) p.present = false;
  ++counters_.poses;
  LinkEvent e = event(LinkEventKind::kPose, now_us);
  e.pose = pose_;
  e.pose.time_us = now_us;
  emit(e);
}

// ---- supervision --------------------------------------------------------------------------------

void BoardLink::watch_bus_off(std::uint64_t now_us) {
  const bool off = bus_.bus_off();
  if (off && !bus_off_) {
    bus_off_ = true;
    ++counters_.bus_off_events;
    fault_bits_ |= kFaultBitBusOff;
    inhibited_ = true;
    outstanding_.active = false;
    queue_.purge(TxClass::kMotion);
    emit(event(LinkEventKind::kBusOff, now_us));
  } else if (!off && bus_off_) {
    bus_off_ = false;
    emit(event(LinkEventKind::kBusOffRecovered, now_us));
    (void)queue_fault(FaultCode::kBusOff, counters_.bus_off_events);
  }
}

void BoardLink::supervise_heartbeat(std::uint64_t now_us) {
  if (!heartbeat_alive_ || now_us - last_heartbeat_us_ <= config_.heartbeat_timeout_us) return;
  heartbeat_alive_ = false;
  ++counters_.heartbeat_losses;
  fault_bits_ |= kFaultBitHeartbeatLost;
  command_check_.reset();
  const std::uint64_t silent_ms = (now_us - last_heartbeat_us_) / 1000u;
  stop_with_fault(StopReason::kHeartbeatLost, FaultCode::kHeartbeatLost,
                  static_cast<std::uint32_t>(silent_ms > 0xFFFFFFFFu ? 0xFFFFFFFFu : silent_ms));
  emit(event(LinkEventKind::kHeartbeatLost, now_us));
}

void BoardLink::supervise_ack(std::uint64_t now_us) {
  if (!outstanding_.active || !outstanding_.on_bus) return;
  if (now_us - outstanding_.sent_at_us < config_.ack_timeout_us) return;
  if (outstanding_.retries < config_.max_motion_retries) {
    ++outstanding_.retries;
    ++counters_.motion_retries;
    if (push_motion_frame() == Status::kOk) outstanding_.on_bus = false;
    return;  // if the queue was full the timer keeps running and the next poll tries again
  }
  const std::uint16_t seq = outstanding_.motion.sequence;
  outstanding_.active = false;
  ++counters_.motion_timeouts;
  fault_bits_ |= kFaultBitAckTimeout;
  stop_with_fault(StopReason::kAckTimeout, FaultCode::kAckTimeout, seq);
  LinkEvent e = event(LinkEventKind::kMotionTimedOut, now_us);
  e.sequence = seq;
  emit(e);
}

void BoardLink::stop_with_fault(StopReason reason, FaultCode code, std::uint32_t data) {
  (void)queue_stop(reason, code);
  if (code != FaultCode::kNone) (void)queue_fault(code, data);
}

void BoardLink::send_board_heartbeat(std::uint64_t now_us) {
  if (config_.board_heartbeat_period_us == 0 || now_us < next_board_heartbeat_us_) return;
  next_board_heartbeat_us_ = now_us + config_.board_heartbeat_period_us;
  const std::uint64_t uptime_s = (now_us - start_us_) / 1000000u;
  FtHeartbeat h = announced_;
  h.nmt_state = kNmtOperational;
  h.mode = mode_;
  h.uptime_s = static_cast<std::uint16_t>(uptime_s & 0xFFFFu);
  CanFrame f;
  if (encode(h, config_.node_id, f) == Status::kOk) (void)push(TxClass::kStatus, f);
}

void BoardLink::transmit(std::uint64_t now_us) {
  CanFrame f;
  TxClass c;
  while (queue_.front(f, c)) {
    const CanSendResult r = bus_.send(f);
    if (r == CanSendResult::kQueueFull || r == CanSendResult::kBusOff) return;  // stays queued
    queue_.pop(c);
    if (r == CanSendResult::kError) {
      ++counters_.tx_errors;
      continue;
    }
    ++counters_.tx_sent;
    if (c == TxClass::kMotion && outstanding_.active && !outstanding_.on_bus) {
      outstanding_.on_bus = true;
      outstanding_.sent_at_us = now_us;
    }
  }
}

// ---- queueing -----------------------------------------------------------------------------------

Status BoardLink::push_motion_frame() {
  outstanding_.motion.counter = motion_counter_.next();
  CanFrame f;
  const Status s = encode(outstanding_.motion, config_.node_id, f);
  if (s != Status::kOk) return s;
  return push(TxClass::kMotion, f);
}

Result<std::uint16_t> BoardLink::queue_motion(MotionPrimitive primitive, MotionPhase phase, std::uint16_t step) {
  if (!is_valid_primitive(static_cast<std::uint8_t>(primitive)) ||
      static_cast<std::uint8_t>(phase) >= kMotionPhaseCount) {
    return Status::kInvalidArgument;
  }
  if (inhibited_ || !heartbeat_alive_ || bus_off_) return Status::kRefused;
  if (outstanding_.active) return Status::kBusy;
  if (queue_.free_slots(TxClass::kMotion) == 0) {
    queue_.count_drop(TxClass::kMotion);
    fault_bits_ |= kFaultBitTxDropped;
    return Status::kFull;
  }
  outstanding_ = Outstanding{};
  outstanding_.active = true;
  outstanding_.motion = FtMotion{0, primitive, phase, step, next_sequence_};
  const Status s = push_motion_frame();
  if (s != Status::kOk) {
    outstanding_.active = false;
    return s;
  }
  last_sequence_ = next_sequence_;
  next_sequence_ = static_cast<std::uint16_t>(next_sequence_ + 1);
  return last_sequence_;
}

Status BoardLink::queue_stop(StopReason reason, FaultCode code) {
  inhibited_ = true;
  outstanding_.active = false;
  queue_.purge(TxClass::kMotion);
  const FtStop m{stop_counter_.next(), reason, code, last_sequence_};
  CanFrame f;
  const Status s = encode(m, config_.node_id, f);
  if (s != Status::kOk) return s;
  return push(TxClass::kSafety, f);
}

void BoardLink::emergency_stop(FaultCode code, std::uint32_t data, std::uint64_t now_us) {
  queue_.purge(TxClass::kStatus);
  queue_.purge(TxClass::kTelemetry);
  queue_.purge(TxClass::kService);
  stop_with_fault(StopReason::kFault, code, data);  // purges motion, inhibits
  transmit(now_us);
}

Status BoardLink::queue_fault(FaultCode code, std::uint32_t data) {
  CanFrame f;
  const Status s = encode(make_fault(code, data), config_.node_id, f);
  if (s != Status::kOk) return s;
  return push(TxClass::kSafety, f);
}

Status BoardLink::queue_status(const FtStatus& status) {
  FtStatus m = status;
  m.fault_bits = static_cast<std::uint16_t>(m.fault_bits | fault_bits_);
  CanFrame f;
  const Status s = encode(m, config_.node_id, f);
  if (s != Status::kOk) return s;
  return push(TxClass::kStatus, f);
}

Status BoardLink::queue_status(const FtStatus& status, const FtProgress& progress) {
  FtStatus m = status;
  m.fault_bits = static_cast<std::uint16_t>(m.fault_bits | fault_bits_);
  CanFrame status_frame;
  CanFrame progress_frame;
  if (encode(m, config_.node_id, status_frame) != Status::kOk ||
      encode(progress, config_.node_id, progress_frame) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  if (queue_.free_slots(TxClass::kStatus) < 2) {
    queue_.count_drop(TxClass::kStatus);
    fault_bits_ |= kFaultBitTxDropped;
    return Status::kFull;
  }
  (void)push(TxClass::kStatus, status_frame);
  return push(TxClass::kStatus, progress_frame);
}

Status BoardLink::queue_wrench(const Wrench& wrench, std::uint16_t sample) {
  if (queue_.free_slots(TxClass::kTelemetry) < 2) {
    queue_.count_drop(TxClass::kTelemetry);
    fault_bits_ |= kFaultBitTxDropped;
    return Status::kFull;
  }
  CanFrame force;
  CanFrame torque;
  if (encode(make_force(wrench, sample), config_.node_id, force) != Status::kOk ||
      encode(make_torque(wrench, sample), config_.node_id, torque) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  (void)push(TxClass::kTelemetry, force);
  return push(TxClass::kTelemetry, torque);
}

namespace {
template <typename Message>
Status queue_service_frame(PriorityTxQueue& queue, const Message& m, std::uint8_t node_id) {
  CanFrame f;
  const Status s = encode(m, node_id, f);
  if (s != Status::kOk) return s;
  return queue.push(TxClass::kService, f);  // a full service class is not a link fault
}
}  // namespace

Status BoardLink::queue_monitor(const FtMonitor& m) {
  CanFrame f;
  const Status s = encode(m, config_.node_id, f);
  if (s != Status::kOk) return s;
  return push(TxClass::kTelemetry, f);
}

Status BoardLink::queue_service(const FtTransfer& m) { return queue_service_frame(queue_, m, config_.node_id); }
Status BoardLink::queue_service(const FtIdentity& m) { return queue_service_frame(queue_, m, config_.node_id); }

}  // namespace ftskill::proto
