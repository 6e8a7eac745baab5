// firmware/proto/board_link.hpp — the board's end of the CAN link: reception, E2E, supervision,
// prioritised transmission. The controller talks to the robot only through this class.
//
// Integration (one owner, the cooperative scheduler; no interrupts touch it):
//
//   proto::BoardLink link(can_bus, proto::BoardLinkConfig{});   // static instance in the port
//   every 1 ms (safety task):  link.poll(clock.now_us());
//                              proto::LinkEvent e; while (link.next_event(e)) { ... }
//   to move the robot:         auto seq = link.queue_motion(MotionPrimitive::kZMinus,
//                                                           proto::MotionPhase::kInsertion, 100);
//   to stop:                   link.queue_stop(proto::StopReason::kOverload, proto::FaultCode::kForceOverload);
//   periodically:              link.queue_status(status, progress); link.queue_wrench(wrench, sample);
//
// poll(now) does, in this order:
//   1. bus-off watch: a transition into bus-off raises kBusOff, stops the motion in flight and
//      inhibits motion; the transition out raises kBusOffRecovered and queues FT_FAULT (bus off,
//      data = bus-off count). Recovery itself is the controller's (ISO 11898-1: 128 x 11 recessive
//      bits; bxCAN does it with ABOM, see drivers/bxcan): the link never resets the bus.
//   2. reception: at most config.max_rx_per_poll frames from CanBus::receive(). Each is decoded
//      (proto::decode) and, for ROBOT_COMMAND, counter-checked (E2eCounterCheck). Refused frames
//      are counted per reason (LinkCounters) and latch kFaultBitRxRejected. Accepted frames become
//      events or supervision input.
//   3. robot heartbeat: armed by the first ROBOT_HEARTBEAT. When none arrived for
//      config.heartbeat_timeout_us: FT_STOP (kHeartbeatLost), FT_FAULT (kHeartbeatLost, data = ms
//      since the last one), motion inhibited, event kHeartbeatLost, command counter check reset.
//      A heartbeat after that raises kHeartbeatRestored (motion stays inhibited until a command).
//      A heartbeat whose RobotState differs from the last one raises kRobotState (the first does).
//   4. motion acknowledgement: one FT_MOTION is outstanding at a time. Not acknowledged within
//      config.ack_timeout_us of leaving the queue: sent again (same sequence, next counter), at
//      most config.max_motion_retries times; then FT_STOP (kAckTimeout), FT_FAULT (kAckTimeout,
//      data = sequence), motion inhibited, event kMotionTimedOut. An ack "failed" gives FT_STOP
//      (kFault, kMotionFailed), FT_FAULT (kMotionFailed), inhibition and kMotionFailed.
//   5. board heartbeat: FT_HEARTBEAT every config.board_heartbeat_period_us.
//   6. transmission: queued frames go to CanBus::send() in priority order (fault/stop > motion >
//      status > telemetry > service) until the bus refuses one (it stays queued) or the queue is
//      empty.
//
// The service frames: ROBOT_TRANSFER messages are decoded and queued for the image transfer
// (next_transfer(); at most kTransferCapacity wait, more are counted in transfer_rx_dropped: the
// transfer protocol resends them), and FT_TRANSFER answers and FT_IDENTITY rows go out in the
// service class, below the telemetry, so a transfer never delays a stop, a motion, the status or
// the wrench. The three ROBOT_POSE frames are E2E-checked (each its own counter) and assembled:
// when the three carry the same sample number and arrived within config.pose_window_us of each
// other, the event kPose carries the pose.
//
// Motion is inhibited at start and after any stop, heartbeat loss, ack failure or bus-off. It is
// enabled again by an accepted ROBOT_COMMAND acquire / insert / monitor / reposition done while the
// robot heartbeat is alive. queue_motion() refuses (kRefused) while inhibited.
//
// Cost: poll() is O(max_rx_per_poll + queued frames) with one CRC per E2E frame; every queue_*
// call is O(1). No allocation. Memory: about 0.5 KiB (queues of CanFrame, events).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/ring.hpp"
#include "platform/can_bus.hpp"
#include "platform/status.hpp"
#include "platform/wrench.hpp"
#include "core/pose.hpp"
#include "proto/e2e.hpp"
#include "proto/messages.hpp"
#include "proto/tx_queue.hpp"

namespace ftskill::proto {

struct BoardLinkConfig {
  std::uint8_t node_id = kDefaultNodeId;              // 1..15; invalid -> contract violation
  std::uint32_t heartbeat_timeout_us = 100000;        // robot heartbeat supervision
  std::uint32_t ack_timeout_us = 200000;              // per FT_MOTION transmission
  std::uint8_t max_motion_retries = 3;                // retransmissions before giving up
  std::uint32_t board_heartbeat_period_us = 100000;   // FT_HEARTBEAT; 0 = never
  std::uint8_t max_counter_delta = 3;                 // E2E: lost ROBOT_COMMANDs tolerated
  std::uint8_t counter_sync_frames = 2;               // E2E: re-synchronisation run
  std::uint8_t max_rx_per_poll = 32;                  // bound on the work of one poll()
  std::uint32_t pose_window_us = 30000;               // the three ROBOT_POSE frames of one pose
};

enum class LinkEventKind : std::uint8_t {
  kCommand,            // `command` holds the accepted ROBOT_COMMAND
  kMotionAcked,        // `ack`: the outstanding motion was done
  kMotionFailed,       // `ack`: the robot reported the motion failed (link sent FT_STOP + FT_FAULT)
  kMotionTimedOut,     // `sequence`: no ack after the retries (link sent FT_STOP + FT_FAULT)
  kToolOrientation,    // `orientation` holds the gravity direction (Q14)
  kHeartbeatLost,      // link sent FT_STOP + FT_FAULT
  kHeartbeatRestored,
  kBusOff,
  kBusOffRecovered,
  kRobotState,         // `robot_state`: ROBOT_HEARTBEAT's state changed (0 idle, 1 ready, 2 moving, 3 fault)
  kPose,               // `pose`: the three ROBOT_POSE frames of one sample arrived
};

struct LinkEvent {
  LinkEventKind kind;
  std::uint64_t time_us;  // the poll() time it was detected
  RobotCommand command;
  RobotMotionAck ack;
  RobotToolOrientation orientation;
  std::uint16_t sequence;
  std::uint8_t robot_state;
  RobotPose pose;
};

struct LinkCounters {
  std::uint32_t rx_accepted = 0;
  std::uint32_t rx_unknown_id = 0;       // not ours, another node's, or a board->robot id
  std::uint32_t rx_wrong_format = 0;     // extended or remote
  std::uint32_t rx_wrong_length = 0;
  std::uint32_t rx_bad_crc = 0;
  std::uint32_t rx_bad_value = 0;
  std::uint32_t rx_repeated_counter = 0;
  std::uint32_t rx_wrong_sequence = 0;   // stale or out-of-order counter
  std::uint32_t rx_unexpected_ack = 0;   // an ack for no or another outstanding motion
  std::uint32_t tx_sent = 0;
  std::uint32_t tx_errors = 0;           // frames the bus refused with kError (dropped)
  std::uint32_t motion_retries = 0;
  std::uint32_t motion_timeouts = 0;
  std::uint32_t heartbeat_losses = 0;
  std::uint32_t bus_off_events = 0;
  std::uint32_t events_dropped = 0;      // the event queue was full
  std::uint32_t transfer_rx_dropped = 0; // ROBOT_TRANSFER messages the transfer queue had no room for
  std::uint32_t poses = 0;               // poses assembled
  std::uint32_t pose_frames_unmatched = 0;  // pose frames replaced before their sample was complete
  std::uint32_t rx_rejected() const {
    return rx_unknown_id + rx_wrong_format + rx_wrong_length + rx_bad_crc + rx_bad_value + rx_repeated_counter +
           rx_wrong_sequence;
  }
};

class BoardLink {
 public:
  static constexpr std::size_t kEventCapacity = 16;
  static constexpr std::size_t kTransferCapacity = 24;  // a window of 16 segments and its commands

  BoardLink(CanBus& bus, const BoardLinkConfig& config);
  BoardLink(const BoardLink&) = delete;
  BoardLink& operator=(const BoardLink&) = delete;

  void poll(std::uint64_t now_us);
  // Oldest pending event; false when none. O(1).
  bool next_event(LinkEvent& out);
  // Oldest ROBOT_TRANSFER message for the image transfer; false when none. O(1).
  bool next_transfer(RobotTransfer& out) { return transfers_.pop(out); }
  // FT_TRANSFER (an answer of the image transfer) and FT_IDENTITY (one row) in the service class:
  // kFull when it has no room (counted in tx_dropped(kService); not a link fault: the caller
  // waits for service_slots()), kInvalidArgument for a message encode() refuses.
  Status queue_service(const FtTransfer& m);
  Status queue_service(const FtIdentity& m);
  std::size_t service_slots() const { return queue_.free_slots(TxClass::kService); }

  // Queue one corrective motion; returns its sequence number.
  //   kInvalidArgument: primitive is kNone or invalid, phase invalid
  //   kRefused: motion inhibited (see above) or robot heartbeat not alive
  //   kBusy: a motion is still waiting for its ack
  //   kFull: the motion class is full (counted)
  Result<std::uint16_t> queue_motion(MotionPrimitive primitive, MotionPhase phase, std::uint16_t step);
  // FT_STOP, then silence: cancels the outstanding motion, purges queued motions, inhibits motion.
  // kFull when the safety class is full (counted; motion is inhibited anyway).
  Status queue_stop(StopReason reason, FaultCode code);
  // FT_FAULT with the code's EMCY class. kFull when the safety class is full (counted).
  Status queue_fault(FaultCode code, std::uint32_t data);
  // The safe-state path (a contract violation, a CPU fault): drops every queued motion, status and
  // telemetry frame, queues FT_STOP (reason kFault) and FT_FAULT with code and data, and hands the
  // safety frames to the bus at once, without waiting for the next poll(). Callable with
  // interrupts off; bounded by the queue's safety capacity. Motion stays inhibited.
  void emergency_stop(FaultCode code, std::uint32_t data, std::uint64_t now_us);
  // FT_STATUS; the link ORs its own latched fault bits into status.fault_bits. kInvalidArgument
  // for out-of-range fields, kFull when the status class is full (counted).
  Status queue_status(const FtStatus& status);
  // FT_STATUS as above followed by FT_PROGRESS, both or neither: kFull (counted, nothing queued)
  // when the status class has fewer than two free slots, kInvalidArgument (nothing queued) when
  // either message is out of range. The status task sends this pair every period.
  Status queue_status(const FtStatus& status, const FtProgress& progress);
  // FT_WRENCH_FORCE and FT_WRENCH_TORQUE with the same sample number, both or neither (kFull).
  Status queue_wrench(const Wrench& wrench, std::uint16_t sample);
  // FT_MONITOR, in the telemetry class (a monitor's report is telemetry: a full class drops it,
  // counted, kFull); kInvalidArgument for a message encode() refuses.
  Status queue_monitor(const FtMonitor& m);
  // The mode FT_HEARTBEAT reports.
  void set_mode(BoardMode mode) { mode_ = mode; }
  // What else FT_HEARTBEAT (version 2) reports: the active strategy, the monitors that run (bit
  // mask), whether the configuration is the development default or a stored record.
  void set_announced(StrategyId strategy, std::uint8_t monitors, ConfigurationState configuration) {
    announced_.strategy = strategy;
    announced_.monitors = monitors;
    announced_.configuration = configuration;
  }

  bool motion_outstanding() const { return outstanding_.active; }
  bool motion_inhibited() const { return inhibited_; }
  bool robot_heartbeat_alive() const { return heartbeat_alive_; }
  bool bus_off() const { return bus_off_; }
  // Latched link conditions as FT_STATUS fault bits (heartbeat lost, ack timeout, motion failed,
  // bus off, tx dropped, rx rejected); clear_fault_bits() resets the latch.
  std::uint16_t fault_bits() const { return fault_bits_; }
  void clear_fault_bits() { fault_bits_ = 0; }
  const LinkCounters& counters() const { return counters_; }
  std::uint32_t tx_dropped(TxClass c) const { return queue_.dropped(c); }
  std::uint8_t node_id() const { return config_.node_id; }

 private:
  struct Outstanding {
    bool active = false;
    bool on_bus = false;  // left the queue; the ack timer runs
    std::uint64_t sent_at_us = 0;
    std::uint8_t retries = 0;
    FtMotion motion = {};
  };

  void watch_bus_off(std::uint64_t now_us);
  void receive_frames(std::uint64_t now_us);
  void handle(const CanFrame& f, std::uint64_t now_us);
  void supervise_heartbeat(std::uint64_t now_us);
  void supervise_ack(std::uint64_t now_us);
  void send_board_heartbeat(std::uint64_t now_us);
  void transmit(std::uint64_t now_us);
  void emit(const LinkEvent& e);
  LinkEvent event(LinkEventKind kind, std::uint64_t now_us) const;
  void stop_with_fault(StopReason reason, FaultCode code, std::uint32_t data);
  // A ROBOT_POSE frame: counter-checked (false: refused, counted), then kept until its sample's
  // other two frames arrive.
  template <typename Pose>
  bool take_pose(const Pose& m, std::size_t part, std::uint64_t now_us);
  void assemble_pose(std::uint64_t now_us);
  bool counter_accepted(E2eCounterCheck& check, std::uint8_t counter);
  Status push_motion_frame();
  Status push(TxClass c, const CanFrame& f);

  CanBus& bus_;
  BoardLinkConfig config_;
  PriorityTxQueue queue_;
  E2eCounter stop_counter_;
  E2eCounter motion_counter_;
  E2eCounterCheck command_check_;
  Outstanding outstanding_;
  std::uint16_t next_sequence_ = 1;
  std::uint16_t last_sequence_ = 0;

  bool heartbeat_armed_ = false;
  bool heartbeat_alive_ = false;
  std::uint8_t robot_state_ = 0xFF;  // none heard yet
  std::uint64_t last_heartbeat_us_ = 0;
  bool inhibited_ = true;
  bool bus_off_ = false;
  std::uint64_t next_board_heartbeat_us_ = 0;
  std::uint64_t start_us_ = 0;
  bool started_ = false;
  BoardMode mode_ = BoardMode::kIdle;
  FtHeartbeat announced_{};  // strategy, monitors and configuration of the next FT_HEARTBEAT
  std::uint16_t fault_bits_ = 0;

  // The parts of the pose being assembled: XY, Z, rotation.
  struct PosePart {
    bool present = false;
    std::uint8_t sample = 0;
    std::uint64_t time_us = 0;
  };
  static constexpr std::size_t kPoseParts = 3;
  E2eCounterCheck pose_checks_[kPoseParts];
  PosePart pose_parts_[kPoseParts];
  RobotPose pose_{};

  Ring<LinkEvent, kEventCapacity> events_;
  Ring<RobotTransfer, kTransferCapacity> transfers_;
  LinkCounters counters_;
};

}  // namespace ftskill::proto
