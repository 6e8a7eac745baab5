#include "canio/demo.hpp"

#include <cmath>

#include "can_sim/can_sim.hpp"
#include "host/host_clock.hpp"
#include "proto/board_link.hpp"
#include "robot/robot_link.hpp"

namespace ftskill::canio {

DemoResult run_demo(CaptureWriter& capture, const DemoOptions& options) {
  host::SimulatedClock clock;
  can_sim::SimCanNetwork net(clock);
  proto::BoardLinkConfig board_config;
  board_config.node_id = options.node_id;
  proto::BoardLink board(net.endpoint(0), board_config);
  proto::RobotLinkConfig robot_config;
  robot_config.node_id = options.node_id;
  proto::RobotLink robot(net.endpoint(1), robot_config);
  can_sim::SimCanEndpoint& listener = net.endpoint(2);

  DemoResult result;
  int next_primitive = 0;
  bool inserting = false;
  bool withheld_once = false;
  std::uint64_t ack_due_us = 0;
  std::uint16_t ack_sequence = 0;
  std::uint16_t sample = 0;
  const std::uint64_t end_us = static_cast<std::uint64_t>(options.duration_ms) * 1000u;
  const std::uint64_t heartbeat_stop_us = end_us > 300000 ? end_us - 300000 : end_us / 2;

  for (std::uint64_t t = 0; t <= end_us; t += 1000) {
    clock.advance_to_us(t);
    if (t == heartbeat_stop_us) robot.set_heartbeat_enabled(false);
    robot.poll(t);
    if (t == 10000) (void)robot.send_tool_orientation(0, 0, -16384);
    if (t == 20000) (void)robot.send_command(proto::RobotCommandCode::kTare, 0, 0);
    if (t == 25000) (void)robot.send_command(proto::RobotCommandCode::kIdentify, 0, 0);
    if (t == 30000) (void)robot.send_command(proto::RobotCommandCode::kInsert, 0, 25000);
    if (t >= 10000 && t % 10000 == 0) {
      // The pose at 100 Hz: the tool 0.4 m in front of the base, descending 1 mm a second.
      RobotPose pose;
      pose.x_um = 400000;
      pose.z_um = 300000 - static_cast<std::int32_t>(t / 1000);
      pose.pitch_cdeg = 18000;
      (void)robot.send_pose(pose);
    }
    proto::RobotEvent re;
    while (robot.next_event(re)) {
      if (re.kind == proto::RobotEventKind::kMotion) {
        ack_sequence = re.message.motion.sequence;
        ack_due_us = t + 5000;
      }
    }
    if (ack_due_us != 0 && t >= ack_due_us) {
      if (!withheld_once && ack_sequence == 3) {
        withheld_once = true;  // the board will time out and resend sequence 3
      } else {
        (void)robot.send_ack(ack_sequence, proto::AckResult::kDone);
      }
      ack_due_us = 0;
    }

    board.poll(t);
    proto::LinkEvent e;
    while (board.next_event(e)) {
      if (e.kind == proto::LinkEventKind::kCommand && e.command.command == proto::RobotCommandCode::kInsert) inserting = true;
      if (e.kind == proto::LinkEventKind::kCommand && e.command.command == proto::RobotCommandCode::kIdentify) {
        for (std::uint8_t row = 0; row < proto::kIdentityRows; ++row) {
          proto::FtIdentity id{};
          id.row = row;
          id.firmware_minor = 1;
          id.protocol_version = proto::kProtocolVersion;
          id.node_id = options.node_id;
          id.image_count = 1;
          (void)board.queue_service(id);
        }
      }
      if (e.kind == proto::LinkEventKind::kMotionAcked) ++result.motions_acked;
      if (e.kind == proto::LinkEventKind::kHeartbeatLost) {
        result.heartbeat_loss_seen = true;
        inserting = false;
      }
    }
    board.set_mode(inserting ? proto::BoardMode::kInserting : proto::BoardMode::kIdle);
    if (inserting && !board.motion_outstanding()) {
      const auto p = static_cast<MotionPrimitive>(next_primitive % kMotionPrimitiveCount);
      const auto phase = next_primitive < kMotionPrimitiveCount ? proto::MotionPhase::kAlignment : proto::MotionPhase::kInsertion;
      if (board.queue_motion(p, phase, 100).ok()) ++next_primitive;
    }
    if (t % 10000 == 0) {
      Wrench w;
      const float s = static_cast<float>(t) * 1e-6f;
      w.fx = 2.0f * std::sin(6.0f * s);
      w.fy = -1.5f * std::cos(4.0f * s);
      w.fz = -10.0f - 5.0f * s;
      w.mx = 0.05f * std::sin(3.0f * s);
      w.my = -0.04f;
      w.mz = 0.001f * static_cast<float>(t / 10000);
      (void)board.queue_wrench(w, sample++);
      if (inserting) {
        // A contact-state monitor's report beside the wrench (the demo's map: a 22 x 15 lattice).
        proto::FtMonitor mon{};
        mon.flags = proto::kMonitorFlagInContact;
        mon.unit_x = static_cast<std::uint8_t>(sample % 22);
        mon.unit_y = static_cast<std::uint8_t>(sample % 15);
        mon.label = static_cast<std::uint8_t>(sample % 6);
        mon.distance = static_cast<std::uint16_t>(400 + sample);
        mon.sequence = static_cast<std::uint8_t>(sample);
        (void)board.queue_monitor(mon);
      }
    }
    if (t % 100000 == 50000) {
      proto::FtStatus st{};
      st.mode = inserting ? proto::BoardMode::kInserting : proto::BoardMode::kIdle;
      st.zone = inserting ? proto::Zone::kLearning : proto::Zone::kNone;
      st.progress_half_percent = static_cast<std::uint8_t>(inserting ? (next_primitive * 4 > 200 ? 200 : next_primitive * 4) : 0);
      st.pkb_count = 12;
      st.ekb_count = static_cast<std::uint16_t>(next_primitive);
      // The demo's counts: the first 12 motions are alignment, the rest count as insertion (Z-).
      proto::FtProgress pr{};
      pr.motions = static_cast<std::uint16_t>(next_primitive);
      const int alignment = next_primitive < kMotionPrimitiveCount ? next_primitive : kMotionPrimitiveCount;
      pr.alignment_motions = static_cast<std::uint16_t>(alignment);
      pr.z_minus_motions = static_cast<std::uint16_t>(pr.motions - pr.alignment_motions);
      pr.patterns_learned = static_cast<std::uint16_t>(next_primitive / 4);
      (void)board.queue_status(st, pr);
    }
    board.poll(t);  // send what was queued in this step

    CanRxFrame rx;
    while (listener.receive(rx)) capture.write(rx.frame, options.epoch_us + rx.timestamp_us);
  }
  capture.flush();
  result.frames = capture.frames();
  result.retries = board.counters().motion_retries;
  return result;
}

}  // namespace ftskill::canio
