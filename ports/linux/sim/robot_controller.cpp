// ports/linux/sim/robot_controller.cpp — see robot_controller.hpp.
#include "sim/robot_controller.hpp"

#include <cmath>

namespace ftskill::sim {

SimRobotController::SimRobotController(Cell& cell, CanBus& bus, const Clock& clock, const RobotControllerConfig& c)
    : cell_(cell), bus_(bus), clock_(clock), config_(c) {
  timestep_us_ = static_cast<std::uint32_t>(std::lround(cell.params().timestep_s * 1e6));
  next_heartbeat_us_ = clock.now_us();
  next_orientation_us_ = clock.now_us();
  next_pose_us_ = clock.now_us();
  physics_us_ = clock.now_us();
}

void SimRobotController::new_episode() {
  moving_ = false;
  stopped_ = false;
  has_stop_ = false;
  has_last_sequence_ = false;
  move_steps_ = 0;
  still_run_ = 0;
  physics_us_ = clock_.now_us();
}

void SimRobotController::send(const CanFrame& f) {
  if (bus_.send(f) != CanSendResult::kSent) ++counters_.tx_dropped;
}

bool SimRobotController::command(proto::RobotCommandCode code, std::uint8_t option, std::uint32_t argument) {
  proto::RobotCommand m{};
  m.counter = command_counter_.next();
  m.command = code;
  m.option = option;
  m.argument = argument;
  CanFrame f;
  if (!ok(proto::encode(m, config_.node_id, f))) return false;
  stopped_ = false;
  has_stop_ = false;
  ++counters_.commands_sent;
  const bool sent = bus_.send(f) == CanSendResult::kSent;
  if (!sent) ++counters_.tx_dropped;
  return sent;
}

void SimRobotController::send_heartbeat() {
  proto::RobotHeartbeat hb{};
  hb.robot_state = moving_ ? 2 : 1;
  hb.alive = alive_++;
  CanFrame f;
  if (ok(proto::encode(hb, config_.node_id, f))) send(f);
}

void SimRobotController::send_orientation() {
  const double g_world[3] = {0.0, 0.0, -1.0};
  double g[3];
  cell_.world_vector_in_tool(g_world, g);
  proto::RobotToolOrientation o{};
  o.gx = static_cast<std::int16_t>(std::lround(g[0] * proto::kGravityQ14));
  o.gy = static_cast<std::int16_t>(std::lround(g[1] * proto::kGravityQ14));
  o.gz = static_cast<std::int16_t>(std::lround(g[2] * proto::kGravityQ14));
  CanFrame f;
  if (ok(proto::encode(o, config_.node_id, f))) send(f);
}

void SimRobotController::send_pose() {
  const Pose p = cell_.pose();
  constexpr double kCentidegrees = 18000.0 / 3.14159265358979323846;
  const auto um = [](double m) { return static_cast<std::int32_t>(std::lround(m * 1e6)); };
  const auto cdeg = [&](double rad) { return static_cast<std::int16_t>(std::lround(rad * kCentidegrees)); };
  const std::uint8_t sample = pose_sample_;
  pose_sample_ = static_cast<std::uint8_t>((pose_sample_ + 1) % proto::kPoseSampleCount);
  CanFrame f;
  if (ok(proto::encode(proto::RobotPoseXy{pose_counters_[0].next(), sample, um(p.x_m), um(p.y_m)}, config_.node_id, f))) {
    send(f);
  }
  if (ok(proto::encode(proto::RobotPoseZ{pose_counters_[1].next(), sample, um(p.z_m)}, config_.node_id, f))) send(f);
  if (ok(proto::encode(proto::RobotPoseRotation{pose_counters_[2].next(), sample, cdeg(p.rx_rad), cdeg(p.ry_rad),
                                                cdeg(p.rz_rad)},
                       config_.node_id, f))) {
    send(f);
  }
}

void SimRobotController::start_move(const proto::FtMotion& m) {
  const MotionDirection d = motion_direction(m.primitive);
  const double t = m.step * 1e-6;                               // um -> m
  const double r = m.step * 1e-3 * 3.14159265358979323846 / 180.0;  // mdeg -> rad
  cell_.command_increment(d.axis[0] * t, d.axis[1] * t, d.axis[2] * t, d.axis[5] * r);
  current_ = m;
  moving_ = true;
  move_steps_ = 0;
  still_run_ = 0;
  physics_us_ = clock_.now_us();
  ++counters_.per_primitive[static_cast<int>(m.primitive)];
  ++counters_.per_phase[static_cast<int>(m.phase)];
}

void SimRobotController::finish_move(bool settled) {
  cell_.refresh();
  moving_ = false;
  has_last_sequence_ = true;
  last_sequence_ = current_.sequence;
  last_result_ = proto::AckResult::kDone;
  ++counters_.motions_executed;
  if (!settled) ++counters_.motions_unsettled;
  proto::RobotMotionAck ack{};
  ack.sequence = current_.sequence;
  ack.result = last_result_;
  CanFrame f;
  if (ok(proto::encode(ack, config_.node_id, f))) send(f);
  send_pose();  // the pose the move ended at, right behind its acknowledgement
  if (on_move_) {
    MoveRecord rec;
    rec.sequence = current_.sequence;
    rec.primitive = current_.primitive;
    rec.phase = current_.phase;
    rec.step = current_.step;
    rec.physics_steps = move_steps_;
    rec.settled = settled;
    rec.pose_after = cell_.pose();
    rec.wrench_after = cell_.contact_wrench();
    rec.depth_after_m = cell_.depth_m();
    on_move_(rec);
  }
}

void SimRobotController::handle(const CanRxFrame& rx) {
  proto::MessageKind kind;
  if (!proto::identify(rx.frame.id, config_.node_id, kind)) return;  // not ours
  if (kind == proto::MessageKind::kFtMotion) {
    proto::FtMotion m{};
    if (proto::decode(rx.frame, config_.node_id, m) != proto::DecodeResult::kOk) {
      ++counters_.frames_refused;
      return;
    }
    if (!proto::accepted(motion_check_.check(m.counter))) {
      ++counters_.counter_refused;
      return;
    }
    if (stopped_) return;  // after FT_STOP: no motion until our next command
    if (moving_) {
      if (m.sequence == current_.sequence) return;  // a retry of the move in progress: ack when done
      proto::RobotMotionAck ack{};
      ack.sequence = m.sequence;
      ack.result = proto::AckResult::kFailed;  // one motion at a time
      CanFrame f;
      if (ok(proto::encode(ack, config_.node_id, f))) send(f);
      ++counters_.motions_failed;
      return;
    }
    if (has_last_sequence_ && m.sequence == last_sequence_) {
      // A retry of the move we already made (our ack was lost or late): acknowledge, do not move.
      proto::RobotMotionAck ack{};
      ack.sequence = m.sequence;
      ack.result = last_result_;
      CanFrame f;
      if (ok(proto::encode(ack, config_.node_id, f))) send(f);
      ++counters_.retries_reacknowledged;
      return;
    }
    start_move(m);
  } else if (kind == proto::MessageKind::kFtStop) {
    proto::FtStop s{};
    if (proto::decode(rx.frame, config_.node_id, s) != proto::DecodeResult::kOk) {
      ++counters_.frames_refused;
      return;
    }
    if (!proto::accepted(stop_check_.check(s.counter))) {
      ++counters_.counter_refused;
      return;
    }
    // Stop now: hold the set-points where they are, the move in progress ends where it is.
    if (moving_) {
      moving_ = false;
      cell_.refresh();
    }
    stopped_ = true;
    has_stop_ = true;
    last_stop_ = s;
    ++counters_.stops;
  }
  // Other board frames (status, wrench telemetry, heartbeat, fault) are informative here.
}

void SimRobotController::advance() {
  const std::uint64_t now = clock_.now_us();
  CanRxFrame rx;
  while (bus_.receive(rx)) handle(rx);
  if (moving_) {
    while (physics_us_ + timestep_us_ <= now && moving_) {
      cell_.step();
      physics_us_ += timestep_us_;
      ++move_steps_;
      still_run_ = cell_.still() ? still_run_ + 1 : 0;
      if (still_run_ >= config_.still_steps) {
        finish_move(true);
      } else if (move_steps_ >= config_.max_move_steps) {
        finish_move(false);
      }
    }
  } else {
    physics_us_ = now;
  }
  if (now >= next_heartbeat_us_) {
    send_heartbeat();
    next_heartbeat_us_ = now + config_.heartbeat_period_us;
  }
  if (now >= next_orientation_us_) {
    send_orientation();
    next_orientation_us_ = now + config_.orientation_period_us;
  }
  if (config_.pose_period_us != 0 && now >= next_pose_us_) {
    send_pose();
    next_pose_us_ = now + config_.pose_period_us;
  }
}

}  // namespace ftskill::sim
