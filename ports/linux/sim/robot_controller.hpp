// ports/linux/sim/robot_controller.hpp — the simulated robot controller: the ROBOT side of
// docs/can-protocol.md, driving the simulated cell. The reference an integrator's robot program
// follows.
//
// What it does on the bus (node id configured, default 1; encoders and decoders of firmware/proto):
//   - sends ROBOT_HEARTBEAT every heartbeat_period_us (state 1 ready / 2 moving / 3 fault, alive
//     counter), and ROBOT_TOOL_ORIENTATION every orientation_period_us (gravity in the tool frame,
//     Q14) so the board can compensate the tool load;
//   - sends ROBOT_COMMAND on request (command(): insert, acquire KB, stop, tare, reposition done),
//     E2E protected with its own alive counter;
//   - accepts FT_MOTION (CRC, E2E counter check, value ranges; refusals counted per reason) and
//     executes each as ONE incremental move of the servo set-points in the tool frame (primitive
//     direction x step: um for X/Y/Z, millidegrees for Rz), steps the physics in lockstep with the
//     clock until the arm is still or the move's time is up (max_move_steps: a real controller
//     reports "done" when its interpolation ends, whatever the compliance still does; such moves
//     are counted as unsettled), then sends ROBOT_MOTION_ACK done. "failed" answers a move that
//     arrives while one is running. A retry of the sequence it executed last is acknowledged
//     again without moving twice;
//   - sends the three ROBOT_POSE frames (the peg's top-face centre in the world frame, which is the
//     robot's base frame here, in µm; its orientation as roll, pitch, yaw in 0.01°) every
//     pose_period_us and right after every acknowledged motion;
//   - on FT_STOP stops executing motions (until the next command it sends) and records the reason.
//
// Lockstep (ArduPilot SITL style): the caller owns the simulated clock and calls advance(now) after
// every clock move. While a move runs, the physics takes one mj_step per timestep of clock time;
// while the arm is idle (settled) nothing changes and no physics runs. So a run depends only on
// the seed and the settings: byte-identical captures.
// Thread model: one caller. Cost: advance() is one physics step per elapsed timestep while moving.
#pragma once

#include <cstdint>
#include <functional>

#include "proto/e2e.hpp"
#include "proto/messages.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "sim/cell.hpp"

namespace ftskill::sim {

struct RobotControllerConfig {
  std::uint8_t node_id = proto::kDefaultNodeId;
  std::uint32_t heartbeat_period_us = 50000;
  std::uint32_t orientation_period_us = 100000;
  std::uint32_t pose_period_us = 10000;  // ROBOT_POSE at 100 Hz (docs/can-protocol.md); 0: after moves only
  int max_move_steps = 240;   // physics steps (120 ms at 0.5 ms) after which a move is reported done;
                              // well inside the board's 200 ms acknowledgement timeout
  int still_steps = 8;        // consecutive still steps that end a move
};

struct RobotCounters {
  std::uint32_t motions_executed = 0;
  std::uint32_t motions_failed = 0;
  std::uint32_t motions_unsettled = 0;   // reported done at max_move_steps, arm still moving
  std::uint32_t retries_reacknowledged = 0;
  std::uint32_t frames_refused = 0;      // decode failures of board frames addressed to us
  std::uint32_t counter_refused = 0;     // E2E counter repeated / wrong sequence
  std::uint32_t stops = 0;
  std::uint32_t commands_sent = 0;
  std::uint32_t tx_dropped = 0;
  std::uint32_t per_primitive[kMotionPrimitiveCount] = {};
  std::uint32_t per_phase[proto::kMotionPhaseCount] = {};
};

// One executed move, for traces and plots.
struct MoveRecord {
  std::uint16_t sequence = 0;
  MotionPrimitive primitive = MotionPrimitive::kNone;
  proto::MotionPhase phase = proto::MotionPhase::kAlignment;
  std::uint16_t step = 0;
  int physics_steps = 0;
  bool settled = false;
  Pose pose_after;
  Wrench wrench_after;   // contact wrench on the peg, tool frame, settled
  double depth_after_m = 0;
};

class SimRobotController {
 public:
  SimRobotController(Cell& cell, CanBus& bus, const Clock& clock, const RobotControllerConfig& config = {});

  // Process received frames, run the physics up to the clock's now, send what is due.
  void advance();
  // Send a ROBOT_COMMAND. Re-enables motion execution after an FT_STOP. False when the bus
  // refused the frame (counted in tx_dropped).
  bool command(proto::RobotCommandCode code, std::uint8_t option = 0, std::uint32_t argument = 0);

  bool moving() const { return moving_; }
  bool stopped() const { return stopped_; }
  bool has_stop() const { return has_stop_; }
  const proto::FtStop& last_stop() const { return last_stop_; }
  const RobotCounters& counters() const { return counters_; }
  // Called after every executed move (not on re-acknowledged retries).
  void on_move(std::function<void(const MoveRecord&)> f) { on_move_ = std::move(f); }
  // Forget the episode's state (a new reset of the cell): idle, not stopped, no last sequence.
  void new_episode();

 private:
  void handle(const CanRxFrame& rx);
  void start_move(const proto::FtMotion& m);
  void finish_move(bool settled);
  void send(const CanFrame& f);
  void send_heartbeat();
  void send_orientation();
  void send_pose();

  Cell& cell_;
  CanBus& bus_;
  const Clock& clock_;
  RobotControllerConfig config_;
  proto::E2eCounter command_counter_;
  proto::E2eCounterCheck motion_check_;
  proto::E2eCounterCheck stop_check_;
  std::uint64_t next_heartbeat_us_ = 0;
  std::uint64_t next_orientation_us_ = 0;
  std::uint64_t next_pose_us_ = 0;
  proto::E2eCounter pose_counters_[3];
  std::uint8_t pose_sample_ = 0;
  std::uint64_t physics_us_ = 0;    // clock time the physics has reached while moving
  std::uint32_t timestep_us_ = 500;
  std::uint8_t alive_ = 0;
  bool moving_ = false;
  bool stopped_ = false;
  bool has_stop_ = false;
  bool has_last_sequence_ = false;
  std::uint16_t last_sequence_ = 0;
  proto::AckResult last_result_ = proto::AckResult::kDone;
  proto::FtMotion current_{};
  int move_steps_ = 0;
  int still_run_ = 0;
  proto::FtStop last_stop_{};
  RobotCounters counters_;
  std::function<void(const MoveRecord&)> on_move_;
};

}  // namespace ftskill::sim
