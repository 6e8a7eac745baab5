// ports/linux/robot/robot_link.hpp — the robot controller's end of the link, for the demo capture
// and tests. Same codec, same E2E rules, mirrored. It is the protocol's other end (namespace proto)
// but never runs on the board, so it lives with the host code, not in firmware/.
//
//   proto::RobotLink robot(bus, proto::RobotLinkConfig{});
//   loop: robot.poll(now);                  // receives FT_*, sends ROBOT_HEARTBEAT on its period
//         proto::RobotEvent e; while (robot.next_event(e)) { ... }
//         robot.send_command(RobotCommandCode::kInsert, 0, 0);
//         robot.send_ack(e.motion.sequence, AckResult::kDone);   // after executing the motion
//         robot.send_tool_orientation(0, 0, -16384);
//
//         robot.send_pose(pose);                 // at 100 Hz and after every executed motion
// FT_MOTION and FT_STOP are CRC- and counter-checked (E2eCounterCheck per message); refused frames
// are counted, never delivered. A FT_MOTION whose sequence equals the last delivered one is a
// retransmission (the board missed our ack): it is delivered with `repeated = true` so the
// controller acknowledges again without moving twice. set_heartbeat_enabled(false) stops the
// heartbeat (to exercise the board's supervision).
// Cost: poll O(max_rx_per_poll); no allocation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/pose.hpp"
#include "core/ring.hpp"
#include "platform/can_bus.hpp"
#include "platform/status.hpp"
#include "proto/e2e.hpp"
#include "proto/messages.hpp"

namespace ftskill::proto {

struct RobotLinkConfig {
  std::uint8_t node_id = kDefaultNodeId;
  std::uint32_t heartbeat_period_us = 50000;
  std::uint8_t max_rx_per_poll = 32;
};

enum class RobotEventKind : std::uint8_t {
  kMotion, kStop, kFault, kStatus, kProgress, kForce, kTorque, kBoardHeartbeat, kIdentity, kTransfer
};

struct RobotEvent {
  RobotEventKind kind;
  std::uint64_t time_us;
  bool repeated;  // kMotion: same sequence as the previous motion (a retry)
  AnyMessage message;
};

struct RobotLinkCounters {
  std::uint32_t rx_accepted = 0;
  std::uint32_t rx_rejected = 0;  // bad id / length / CRC / value
  std::uint32_t rx_counter_errors = 0;
  std::uint32_t tx_sent = 0;
  std::uint32_t tx_failed = 0;
  std::uint32_t events_dropped = 0;
};

class RobotLink {
 public:
  static constexpr std::size_t kEventCapacity = 32;

  RobotLink(CanBus& bus, const RobotLinkConfig& config);
  void poll(std::uint64_t now_us);
  bool next_event(RobotEvent& out);

  Status send_command(RobotCommandCode command, std::uint8_t option, std::uint32_t argument);
  Status send_ack(std::uint16_t sequence, AckResult result);
  Status send_tool_orientation(std::int16_t gx, std::int16_t gy, std::int16_t gz);
  // The three ROBOT_POSE frames of one pose (the next sample number, each frame its own E2E
  // counter): kOk when all three went out, kInvalidArgument (nothing sent) for a position beyond
  // ±8.388607 m, else the first send failure.
  Status send_pose(const RobotPose& pose);
  // One ROBOT_TRANSFER message (the robot's side of an image transfer).
  Status send_transfer(const RobotTransfer& m);
  void set_heartbeat_enabled(bool on) { heartbeat_enabled_ = on; }
  void set_robot_state(std::uint8_t state) { robot_state_ = state; }
  const RobotLinkCounters& counters() const { return counters_; }

 private:
  Status send(const CanFrame& f);
  void emit(const RobotEvent& e);

  CanBus& bus_;
  RobotLinkConfig config_;
  E2eCounter command_counter_;
  E2eCounter pose_counters_[3];
  std::uint8_t pose_sample_ = 0;
  E2eCounterCheck motion_check_;
  E2eCounterCheck stop_check_;
  bool heartbeat_enabled_ = true;
  bool started_ = false;
  std::uint64_t next_heartbeat_us_ = 0;
  std::uint8_t alive_ = 0;
  std::uint8_t robot_state_ = 1;
  bool have_sequence_ = false;
  std::uint16_t last_sequence_ = 0;
  Ring<RobotEvent, kEventCapacity> events_;
  RobotLinkCounters counters_;
};

}  // namespace ftskill::proto
