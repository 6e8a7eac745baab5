#include "robot/robot_link.hpp"

#include "core/contract.hpp"

namespace ftskill::proto {

RobotLink::RobotLink(CanBus& bus, const RobotLinkConfig& config) : bus_(bus), config_(config) {
  FTSKILL_EXPECT(valid_node_id(config.node_id));
}

bool RobotLink::next_event(RobotEvent& out) { return events_.pop(out); }

void RobotLink::emit(const RobotEvent& e) {
  if (!events_.push(e)) ++counters_.events_dropped;
}

Status RobotLink::send(const CanFrame& f) {
  if (bus_.send(f) == CanSendResult::kSent) {
    ++counters_.tx_sent;
    return Status::kOk;
  }
  ++counters_.tx_failed;
  return Status::kBusy;
}

void RobotLink::poll(std::uint64_t now_us) {
  if (!started_) {
    started_ = true;
    next_heartbeat_us_ = now_us;
  }
  CanRxFrame rx;
  for (std::uint8_t i = 0; i < config_.max_rx_per_poll && bus_.receive(rx); ++i) {
    RobotEvent e{};
    e.time_us = now_us;
    MessageKind kind;
    if (!identify(rx.frame.id, config_.node_id, kind) || info(kind).direction != Direction::kBoardToRobot ||
        decode_any(rx.frame, config_.node_id, e.message) != DecodeResult::kOk) {
      ++counters_.rx_rejected;
      continue;
    }
    switch (kind) {
      case MessageKind::kFtMotion:
        if (!accepted(motion_check_.check(e.message.motion.counter))) {
          ++counters_.rx_counter_errors;
          continue;
        }
        e.kind = RobotEventKind::kMotion;
        e.repeated = have_sequence_ && e.message.motion.sequence == last_sequence_;
        have_sequence_ = true;
        last_sequence_ = e.message.motion.sequence;
        break;
      case MessageKind::kFtStop:
        if (!accepted(stop_check_.check(e.message.stop.counter))) {
          ++counters_.rx_counter_errors;
          continue;
        }
        e.kind = RobotEventKind::kStop;
        break;
      case MessageKind::kFtFault: e.kind = RobotEventKind::kFault; break;
      case MessageKind::kFtStatus: e.kind = RobotEventKind::kStatus; break;
      case MessageKind::kFtProgress: e.kind = RobotEventKind::kProgress; break;
      case MessageKind::kFtWrenchForce: e.kind = RobotEventKind::kForce; break;
      case MessageKind::kFtWrenchTorque: e.kind = RobotEventKind::kTorque; break;
      case MessageKind::kFtHeartbeat: e.kind = RobotEventKind::kBoardHeartbeat; break;
      case MessageKind::kFtIdentity: e.kind = RobotEventKind::kIdentity; break;
      case MessageKind::kFtTransfer: e.kind = RobotEventKind::kTransfer; break;
      default: continue;
    }
    ++counters_.rx_accepted;
    emit(e);
  }
  if (heartbeat_enabled_ && config_.heartbeat_period_us != 0 && now_us >= next_heartbeat_us_) {
    next_heartbeat_us_ = now_us + config_.heartbeat_period_us;
    CanFrame f;
    if (encode(RobotHeartbeat{robot_state_, alive_++}, config_.node_id, f) == Status::kOk) (void)send(f);
  }
}

Status RobotLink::send_command(RobotCommandCode command, std::uint8_t option, std::uint32_t argument) {
  CanFrame f;
  const Status s = encode(RobotCommand{command_counter_.peek(), command, option, argument}, config_.node_id, f);
  if (s != Status::kOk) return s;
  const Status sent = send(f);
  if (sent == Status::kOk) (void)command_counter_.next();
  return sent;
}

Status RobotLink::send_ack(std::uint16_t sequence, AckResult result) {
  CanFrame f;
  const Status s = encode(RobotMotionAck{sequence, result}, config_.node_id, f);
  return s == Status::kOk ? send(f) : s;
}

Status RobotLink::send_tool_orientation(std::int16_t gx, std::int16_t gy, std::int16_t gz) {
  CanFrame f;
  const Status s = encode(RobotToolOrientation{gx, gy, gz}, config_.node_id, f);
  return s == Status::kOk ? send(f) : s;
}

Status RobotLink::send_pose(const RobotPose& pose) {
  const std::uint8_t sample = pose_sample_;
  CanFrame frames[3];
  if (encode(RobotPoseXy{pose_counters_[0].peek(), sample, pose.x_um, pose.y_um}, config_.node_id, frames[0]) !=
          Status::kOk ||
      encode(RobotPoseZ{pose_counters_[1].peek(), sample, pose.z_um}, config_.node_id, frames[1]) != Status::kOk ||
      encode(RobotPoseRotation{pose_counters_[2].peek(), sample, pose.roll_cdeg, pose.pitch_cdeg, pose.yaw_cdeg},
             config_.node_id, frames[2]) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  pose_sample_ = static_cast<std::uint8_t>((pose_sample_ + 1) % kPoseSampleCount);
  for (int i = 0; i < 3; ++i) {
    const Status s = send(frames[i]);
    if (s != Status::kOk) return s;
    (void)pose_counters_[i].next();
  }
  return Status::kOk;
}

Status RobotLink::send_transfer(const RobotTransfer& m) {
  CanFrame f;
  const Status s = encode(m, config_.node_id, f);
  return s == Status::kOk ? send(f) : s;
}

}  // namespace ftskill::proto
