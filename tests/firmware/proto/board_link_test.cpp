#include <vector>

#include "doubles/can_bus_spy.hpp"
#include "proto/board_link.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::proto;

namespace {

constexpr std::uint8_t kNode = 1;

CanFrame robot_heartbeat() {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotHeartbeat{1, 0}, kNode, f)));
  return f;
}
CanFrame command(RobotCommandCode c, std::uint8_t counter) {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotCommand{counter, c, 0, 0}, kNode, f)));
  return f;
}
CanFrame ack(std::uint16_t seq, AckResult r = AckResult::kDone) {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotMotionAck{seq, r}, kNode, f)));
  return f;
}

std::vector<MessageKind> kinds(const std::vector<CanFrame>& frames) {
  std::vector<MessageKind> out;
  for (const CanFrame& f : frames) {
    MessageKind k;
    CHECK_TRUE(identify(f.id, kNode, k));
    out.push_back(k);
  }
  return out;
}
int count_kind(const std::vector<CanFrame>& frames, MessageKind k) {
  int n = 0;
  for (MessageKind x : kinds(frames)) n += x == k ? 1 : 0;
  return n;
}

}  // namespace

TEST_GROUP(BoardLink) {
  test::CanBusSpy bus;
  BoardLinkConfig config;
  std::uint64_t now = 1000;
  BoardLink* link = nullptr;

  void setup() override {
    config.board_heartbeat_period_us = 0;  // tests that want it turn it on
    link = new BoardLink(bus, config);
  }
  void teardown() override { delete link; }

  void restart() {
    delete link;
    link = new BoardLink(bus, config);
  }
  void feed(const CanFrame& f) { bus.inject(f, now); }
  void poll_at(std::uint64_t t) {
    now = t;
    link->poll(now);
  }
  // Heartbeat alive and an insert command accepted: motion enabled.
  void start_insertion() {
    feed(robot_heartbeat());
    feed(command(RobotCommandCode::kInsert, 0));
    link->poll(now);
    LinkEvent e;
    while (link->next_event(e)) {
    }
    bus.sent.clear();
  }
  std::uint16_t motion() {
    const Result<std::uint16_t> r = link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100);
    CHECK_TRUE(r.ok());
    return r.value();
  }
};

TEST(BoardLink, MotionIsRefusedBeforeHeartbeatAndCommand) {
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kXPlus, MotionPhase::kAlignment, 100).status() == Status::kRefused);
  feed(robot_heartbeat());
  link->poll(now);
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kXPlus, MotionPhase::kAlignment, 100).status() == Status::kRefused);
  feed(command(RobotCommandCode::kInsert, 0));
  link->poll(now);
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kXPlus, MotionPhase::kAlignment, 100).ok());
}

TEST(BoardLink, AcceptedCommandBecomesAnEvent) {
  feed(command(RobotCommandCode::kTare, 5));
  link->poll(now);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e));
  CHECK_TRUE(e.kind == LinkEventKind::kCommand);
  CHECK_TRUE(e.command.command == RobotCommandCode::kTare);
  CHECK_FALSE(link->next_event(e));
  CHECK_EQUAL(1u, link->counters().rx_accepted);
}

TEST(BoardLink, HeartbeatTimeoutStopsMotionAndRaisesFault) {
  start_insertion();
  motion();
  link->poll(now);
  CHECK_EQUAL(1, count_kind(bus.sent, MessageKind::kFtMotion));
  poll_at(now + 100000);  // exactly the timeout: still alive
  CHECK_TRUE(link->robot_heartbeat_alive());
  poll_at(now + 1);
  CHECK_FALSE(link->robot_heartbeat_alive());
  const auto k = kinds(bus.sent);
  CHECK_TRUE(k.size() == 3 && k[1] == MessageKind::kFtStop && k[2] == MessageKind::kFtFault);
  FtFault fault{};
  CHECK_TRUE(decode(bus.sent[2], kNode, fault) == DecodeResult::kOk);
  CHECK_TRUE(fault.fault_code == FaultCode::kHeartbeatLost);
  CHECK_EQUAL(0x8130, fault.emcy_code);
  FtStop stop{};
  CHECK_TRUE(decode(bus.sent[1], kNode, stop) == DecodeResult::kOk);
  CHECK_TRUE(stop.reason == StopReason::kHeartbeatLost);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e));
  CHECK_TRUE(e.kind == LinkEventKind::kHeartbeatLost);
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).status() == Status::kRefused);
  CHECK(link->fault_bits() & kFaultBitHeartbeatLost);
  CHECK_EQUAL(1u, link->counters().heartbeat_losses);
}

TEST(BoardLink, HeartbeatBackRestoresButMotionNeedsANewCommand) {
  start_insertion();
  poll_at(now + 200000);
  feed(robot_heartbeat());
  poll_at(now + 1000);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kHeartbeatLost);
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kHeartbeatRestored);
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).status() == Status::kRefused);
  feed(command(RobotCommandCode::kInsert, 9));  // any counter: the check was reset by the loss
  link->poll(now);
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).ok());
}

TEST(BoardLink, TheRobotsStateIsAnEventWhenItChanges) {
  const auto heartbeat = [&](std::uint8_t state, std::uint8_t alive) {
    CanFrame f;
    CHECK_TRUE(ok(encode(RobotHeartbeat{state, alive}, kNode, f)));
    feed(f);
    poll_at(now + 1000);
  };
  heartbeat(1, 0);
  heartbeat(1, 1);  // the same state: no event
  heartbeat(2, 2);
  std::vector<std::uint8_t> states;
  LinkEvent e;
  while (link->next_event(e)) {
    if (e.kind == LinkEventKind::kRobotState) states.push_back(e.robot_state);
  }
  CHECK_EQUAL(2u, states.size());
  CHECK_EQUAL(1, states[0]);
  CHECK_EQUAL(2, states[1]);
}

TEST(BoardLink, AckedMotionAllowsTheNextOneWithTheNextSequence) {
  start_insertion();
  const std::uint16_t first = motion();
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).status() == Status::kBusy);
  link->poll(now);
  feed(ack(first));
  feed(robot_heartbeat());
  poll_at(now + 5000);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kMotionAcked);
  CHECK_EQUAL(first, e.ack.sequence);
  const std::uint16_t second = motion();
  CHECK_EQUAL(first + 1, second);
}

TEST(BoardLink, UnacknowledgedMotionIsRetriedWithSameSequenceThenStopsWithFault) {
  config.heartbeat_timeout_us = 10000000;
  restart();
  start_insertion();
  const std::uint16_t seq = motion();
  link->poll(now);
  for (int i = 0; i < 3; ++i) {
    poll_at(now + 199999);
    CHECK_EQUAL(i + 1, count_kind(bus.sent, MessageKind::kFtMotion));
    poll_at(now + 1);  // timeout -> retry queued and sent in the same poll
    CHECK_EQUAL(i + 2, count_kind(bus.sent, MessageKind::kFtMotion));
  }
  std::vector<std::uint8_t> counters;
  for (const CanFrame& f : bus.sent) {
    FtMotion m{};
    CHECK_TRUE(decode(f, kNode, m) == DecodeResult::kOk);
    CHECK_EQUAL(seq, m.sequence);
    counters.push_back(m.counter);
  }
  CHECK_TRUE(counters == (std::vector<std::uint8_t>{0, 1, 2, 3}));
  poll_at(now + 200000);
  CHECK_EQUAL(4, count_kind(bus.sent, MessageKind::kFtMotion));
  CHECK_EQUAL(1, count_kind(bus.sent, MessageKind::kFtStop));
  FtFault fault{};
  CHECK_TRUE(decode(bus.sent.back(), kNode, fault) == DecodeResult::kOk);
  CHECK_TRUE(fault.fault_code == FaultCode::kAckTimeout);
  CHECK_EQUAL(seq, fault.fault_data);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kMotionTimedOut);
  CHECK_EQUAL(3u, link->counters().motion_retries);
  CHECK_TRUE(link->motion_inhibited());
}

TEST(BoardLink, FailedAckStopsWithFault) {
  start_insertion();
  const std::uint16_t seq = motion();
  link->poll(now);
  feed(ack(seq, AckResult::kFailed));
  link->poll(now);
  const auto k = kinds(bus.sent);
  CHECK_TRUE(k.size() == 3 && k[1] == MessageKind::kFtStop && k[2] == MessageKind::kFtFault);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kMotionFailed);
  CHECK(link->fault_bits() & kFaultBitMotionFailed);
}

TEST(BoardLink, AckForAnotherSequenceIsCountedAndIgnored) {
  start_insertion();
  const std::uint16_t seq = motion();
  link->poll(now);
  feed(ack(static_cast<std::uint16_t>(seq + 7)));
  link->poll(now);
  CHECK_TRUE(link->motion_outstanding());
  CHECK_EQUAL(1u, link->counters().rx_unexpected_ack);
}

TEST(BoardLink, RejectsFrameWithStaleCounter) {
  feed(command(RobotCommandCode::kMonitor, 4));
  feed(command(RobotCommandCode::kMonitor, 5));
  feed(command(RobotCommandCode::kMonitor, 4));  // replayed old frame
  link->poll(now);
  CHECK_EQUAL(1u, link->counters().rx_wrong_sequence);
  CHECK_EQUAL(2u, link->counters().rx_accepted);
}

TEST(BoardLink, RejectsFrameWithRepeatedCounter) {
  feed(command(RobotCommandCode::kTare, 4));
  feed(command(RobotCommandCode::kTare, 4));
  link->poll(now);
  CHECK_EQUAL(1u, link->counters().rx_repeated_counter);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e));
  CHECK_FALSE(link->next_event(e));
}

TEST(BoardLink, RejectsAndCountsBadCrcWrongLengthUnknownIdAndWrongFormat) {
  CanFrame bad_crc = command(RobotCommandCode::kTare, 0);
  bad_crc.data[5] ^= 1;
  CanFrame short_hb = robot_heartbeat();
  short_hb.dlc = 1;
  CanFrame foreign;
  foreign.id = 0x555;
  CanFrame other_node;
  CHECK_TRUE(ok(encode(RobotHeartbeat{1, 0}, 2, other_node)));
  CanFrame own_kind;  // a board->robot frame with our id: another board on the bus
  CHECK_TRUE(ok(encode(FtStatus{}, kNode, own_kind)));
  CanFrame ext = robot_heartbeat();
  ext.extended = true;
  for (const CanFrame& f : {bad_crc, short_hb, foreign, other_node, own_kind, ext}) feed(f);
  link->poll(now);
  const LinkCounters& c = link->counters();
  CHECK_EQUAL(1u, c.rx_bad_crc);
  CHECK_EQUAL(1u, c.rx_wrong_length);
  CHECK_EQUAL(3u, c.rx_unknown_id);
  CHECK_EQUAL(1u, c.rx_wrong_format);
  CHECK_EQUAL(0u, c.rx_accepted);
  CHECK_EQUAL(6u, c.rx_rejected());
  CHECK_FALSE(link->robot_heartbeat_alive());
  CHECK(link->fault_bits() & kFaultBitRxRejected);
}

TEST(BoardLink, ReceptionPerPollIsBounded) {
  for (int i = 0; i < 40; ++i) feed(robot_heartbeat());
  link->poll(now);
  CHECK_EQUAL(32u, link->counters().rx_accepted);
  link->poll(now);
  CHECK_EQUAL(40u, link->counters().rx_accepted);
}

TEST(BoardLink, TransmitsFaultAndStopBeforeMotionBeforeStatusBeforeTelemetry) {
  start_insertion();
  bus.next_send_result = CanSendResult::kQueueFull;  // hold everything in the link's queue
  CHECK_TRUE(ok(link->queue_wrench(Wrench{}, 1)));
  CHECK_TRUE(ok(link->queue_status(FtStatus{})));
  motion();
  CHECK_TRUE(ok(link->queue_fault(FaultCode::kSensorFault, 0)));
  link->poll(now);
  CHECK_TRUE(bus.sent.empty());
  bus.next_send_result = CanSendResult::kSent;
  link->poll(now);
  const auto k = kinds(bus.sent);
  const std::vector<MessageKind> expected = {MessageKind::kFtFault, MessageKind::kFtMotion, MessageKind::kFtStatus,
                                             MessageKind::kFtWrenchForce, MessageKind::kFtWrenchTorque};
  CHECK_TRUE(k == expected);
}

TEST(BoardLink, StopPurgesQueuedMotionSoNothingFollowsIt) {
  start_insertion();
  bus.next_send_result = CanSendResult::kQueueFull;
  motion();
  CHECK_TRUE(ok(link->queue_stop(StopReason::kOverload, FaultCode::kForceOverload)));
  bus.next_send_result = CanSendResult::kSent;
  link->poll(now);
  CHECK_EQUAL(0, count_kind(bus.sent, MessageKind::kFtMotion));
  CHECK_EQUAL(1, count_kind(bus.sent, MessageKind::kFtStop));
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).status() == Status::kRefused);
}

TEST(BoardLink, EmergencyStopSendsStopAndFaultAtOnceAndDropsEverythingElse) {
  start_insertion();
  bus.next_send_result = CanSendResult::kQueueFull;  // status, telemetry and a motion wait in the queue
  CHECK_TRUE(ok(link->queue_wrench(Wrench{}, 1)));
  CHECK_TRUE(ok(link->queue_status(FtStatus{})));
  motion();
  bus.next_send_result = CanSendResult::kSent;
  link->emergency_stop(FaultCode::kContractViolation, 5, now);  // no poll(): the safe-state path
  const std::vector<MessageKind> expected = {MessageKind::kFtStop, MessageKind::kFtFault};
  CHECK_TRUE(kinds(bus.sent) == expected);
  FtFault fault{};
  CHECK_TRUE(decode(bus.sent[1], kNode, fault) == DecodeResult::kOk);
  CHECK_TRUE(fault.fault_code == FaultCode::kContractViolation);
  CHECK_EQUAL(5u, fault.fault_data);
  link->poll(now);  // nothing else follows
  CHECK_EQUAL(2u, bus.sent.size());
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).status() == Status::kRefused);
}

TEST(BoardLink, FullTelemetryClassRefusesAndCountsDrops) {
  bus.next_send_result = CanSendResult::kQueueFull;
  int accepted = 0;
  for (int i = 0; i < 6; ++i) accepted += ok(link->queue_wrench(Wrench{}, static_cast<std::uint16_t>(i))) ? 1 : 0;
  CHECK_EQUAL(4, accepted);  // 8 slots, two frames per wrench
  CHECK_EQUAL(2u, link->tx_dropped(TxClass::kTelemetry));
  CHECK(link->fault_bits() & kFaultBitTxDropped);
  FtStatus s{};
  CHECK_TRUE(ok(link->queue_status(s)));
  bus.next_send_result = CanSendResult::kSent;
  link->poll(now);
  FtStatus sent{};
  CHECK_TRUE(decode(bus.sent[0], kNode, sent) == DecodeResult::kOk);
  CHECK(sent.fault_bits & kFaultBitTxDropped);  // the link's latched bits go out in FT_STATUS
}

TEST(BoardLink, StatusWithProgressQueuesBothInOrderOrNeither) {
  bus.next_send_result = CanSendResult::kQueueFull;
  const FtProgress p{12, 5, 3, 7};
  CHECK_TRUE(ok(link->queue_status(FtStatus{}, p)));
  CHECK_TRUE(ok(link->queue_status(FtStatus{}, p)));  // status class: 4 slots, two per pair
  CHECK_TRUE(link->queue_status(FtStatus{}, p) == Status::kFull);
  CHECK_EQUAL(1u, link->tx_dropped(TxClass::kStatus));
  CHECK(link->fault_bits() & kFaultBitTxDropped);
  FtStatus bad_status{};
  bad_status.progress_half_percent = 201;
  CHECK_TRUE(link->queue_status(bad_status, p) == Status::kInvalidArgument);
  CHECK_TRUE(link->queue_status(FtStatus{}, FtProgress{12, 5, 3, 6}) == Status::kInvalidArgument);
  bus.next_send_result = CanSendResult::kSent;
  link->poll(now);
  const std::vector<MessageKind> expected = {MessageKind::kFtStatus, MessageKind::kFtProgress, MessageKind::kFtStatus,
                                             MessageKind::kFtProgress};
  CHECK_TRUE(kinds(bus.sent) == expected);
  FtProgress back{};
  CHECK_TRUE(decode(bus.sent[1], kNode, back) == DecodeResult::kOk);
  CHECK_EQUAL(12, back.motions);
  CHECK_EQUAL(5, back.alignment_motions);
  CHECK_EQUAL(3, back.patterns_learned);
  CHECK_EQUAL(7, back.z_minus_motions);
  CHECK_TRUE(ok(link->queue_status(FtStatus{}, p)));
  link->poll(now);
  FtStatus st{};
  CHECK_TRUE(decode(bus.sent[4], kNode, st) == DecodeResult::kOk);
  CHECK(st.fault_bits & kFaultBitTxDropped);  // the link's latched bits, as with queue_status(status)
}

TEST(BoardLink, BusOffIsReportedAndRecoveryQueuesFaultWithCount) {
  start_insertion();
  bus.bus_off_state = true;
  bus.next_send_result = CanSendResult::kBusOff;
  link->poll(now);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kBusOff);
  CHECK_TRUE(link->bus_off());
  CHECK_TRUE(link->queue_motion(MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100).status() == Status::kRefused);
  bus.bus_off_state = false;
  bus.next_send_result = CanSendResult::kSent;
  feed(robot_heartbeat());
  link->poll(now);
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kBusOffRecovered);
  FtFault fault{};
  CHECK_TRUE(decode(bus.sent.at(0), kNode, fault) == DecodeResult::kOk);
  CHECK_TRUE(fault.fault_code == FaultCode::kBusOff);
  CHECK_EQUAL(0x8140, fault.emcy_code);
  CHECK_EQUAL(1u, fault.fault_data);
}

TEST(BoardLink, BoardHeartbeatGoesOutEveryPeriodWithUptime) {
  config.board_heartbeat_period_us = 100000;
  restart();
  for (std::uint64_t t = 0; t <= 2000000; t += 1000) poll_at(t);
  CHECK_EQUAL(21, count_kind(bus.sent, MessageKind::kFtHeartbeat));
  FtHeartbeat h{};
  CHECK_TRUE(decode(bus.sent.back(), kNode, h) == DecodeResult::kOk);
  CHECK_EQUAL(2, h.uptime_s);
  CHECK_EQUAL(kNmtOperational, h.nmt_state);
}

TEST(BoardLink, ToolOrientationBecomesAnEvent) {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotToolOrientation{0, 16384, 0}, kNode, f)));
  feed(f);
  link->poll(now);
  LinkEvent e;
  CHECK_TRUE(link->next_event(e) && e.kind == LinkEventKind::kToolOrientation);
  CHECK_EQUAL(16384, e.orientation.gy);
}

TEST(BoardLink, RobotStopCommandStopsAndInhibits) {
  start_insertion();
  motion();
  feed(command(RobotCommandCode::kStop, 1));
  link->poll(now);
  CHECK_EQUAL(0, count_kind(bus.sent, MessageKind::kFtMotion));
  FtStop stop{};
  CHECK_TRUE(decode(bus.sent.at(0), kNode, stop) == DecodeResult::kOk);
  CHECK_TRUE(stop.reason == StopReason::kRobotCommand);
  CHECK_TRUE(link->motion_inhibited());
}

namespace {
template <typename Pose>
CanFrame pose_frame(const Pose& m) {
  CanFrame f;
  CHECK_TRUE(ok(encode(m, kNode, f)));
  return f;
}
std::vector<LinkEvent> drain(BoardLink& link) {
  std::vector<LinkEvent> out;
  LinkEvent e;
  while (link.next_event(e)) out.push_back(e);
  return out;
}
}  // namespace

TEST(BoardLink, ThreePoseFramesOfOneSampleBecomeOnePoseEvent) {
  feed(pose_frame(RobotPoseXy{0, 5, 100000, -200000}));
  feed(pose_frame(RobotPoseZ{0, 5, 350000}));
  poll_at(2000);
  CHECK_TRUE(drain(*link).empty());  // the rotation is missing
  feed(pose_frame(RobotPoseRotation{0, 5, 100, -200, 9000}));
  poll_at(3000);
  const std::vector<LinkEvent> events = drain(*link);
  CHECK_EQUAL(1u, events.size());
  CHECK_TRUE(events[0].kind == LinkEventKind::kPose);
  CHECK_EQUAL(100000, events[0].pose.x_um);
  CHECK_EQUAL(-200000, events[0].pose.y_um);
  CHECK_EQUAL(350000, events[0].pose.z_um);
  CHECK_EQUAL(9000, events[0].pose.yaw_cdeg);
  CHECK_EQUAL(3000u, events[0].pose.time_us);
  CHECK_EQUAL(1u, link->counters().poses);
}

TEST(BoardLink, PoseFramesOfDifferentSamplesOrTooFarApartAreNotAPose) {
  feed(pose_frame(RobotPoseXy{0, 1, 1, 1}));
  feed(pose_frame(RobotPoseZ{0, 1, 1}));
  feed(pose_frame(RobotPoseRotation{0, 2, 0, 0, 0}));  // another sample
  poll_at(2000);
  CHECK_TRUE(drain(*link).empty());
  // Sample 3: XY and Z now, the rotation 31 ms later (the window is 30 ms).
  feed(pose_frame(RobotPoseXy{1, 3, 7, 7}));
  feed(pose_frame(RobotPoseZ{1, 3, 7}));
  poll_at(3000);
  feed(pose_frame(RobotPoseRotation{1, 3, 0, 0, 0}));
  poll_at(34001);
  CHECK_TRUE(drain(*link).empty());
  CHECK_EQUAL(0u, link->counters().poses);
  CHECK_TRUE(link->counters().pose_frames_unmatched >= 2);
  // The next complete sample within the window is a pose again.
  feed(pose_frame(RobotPoseXy{2, 4, 9, 9}));
  feed(pose_frame(RobotPoseZ{2, 4, 9}));
  feed(pose_frame(RobotPoseRotation{2, 4, 0, 0, 0}));
  poll_at(35000);
  CHECK_EQUAL(1u, drain(*link).size());
}

TEST(BoardLink, APoseFrameWithARepeatedCounterIsRefused) {
  feed(pose_frame(RobotPoseZ{4, 0, 1}));
  poll_at(2000);
  const std::uint32_t accepted = link->counters().rx_accepted;
  feed(pose_frame(RobotPoseZ{4, 1, 2}));  // same counter: a replayed or stuck frame
  poll_at(3000);
  CHECK_EQUAL(accepted, link->counters().rx_accepted);
  CHECK_EQUAL(1u, link->counters().rx_repeated_counter);
  CHECK_TRUE((link->fault_bits() & kFaultBitRxRejected) != 0);
}

TEST(BoardLink, TransferMessagesAreQueuedForTheTransferAndTheRestCounted) {
  for (std::uint8_t i = 0; i < BoardLink::kTransferCapacity + 3; ++i) {
    RobotTransfer m{};
    m.command = RobotTransferCommand::kData;
    m.sequence = i;
    CanFrame f;
    CHECK_TRUE(ok(encode(m, kNode, f)));
    feed(f);
  }
  poll_at(2000);
  CHECK_TRUE(drain(*link).empty());  // not link events
  RobotTransfer got{};
  for (std::uint8_t i = 0; i < BoardLink::kTransferCapacity; ++i) {
    CHECK_TRUE(link->next_transfer(got));
    CHECK_EQUAL(i, got.sequence);
  }
  CHECK_FALSE(link->next_transfer(got));
  CHECK_EQUAL(3u, link->counters().transfer_rx_dropped);
}

TEST(BoardLink, ServiceFramesGoOutAfterTheTelemetryAndAFullServiceClassIsNoLinkFault) {
  start_insertion();
  FtTransfer answer{};
  answer.command = FtTransferCommand::kAcknowledgement;
  CHECK_TRUE(ok(link->queue_service(answer)));
  FtIdentity id{};
  CHECK_TRUE(ok(link->queue_service(id)));
  CHECK_TRUE(ok(link->queue_wrench(Wrench{}, 1)));
  CHECK_TRUE(ok(link->queue_status(FtStatus{})));
  poll_at(2000);
  const std::vector<MessageKind> order = kinds(bus.sent);
  const std::vector<MessageKind> expected = {MessageKind::kFtStatus, MessageKind::kFtWrenchForce,
                                             MessageKind::kFtWrenchTorque, MessageKind::kFtTransfer,
                                             MessageKind::kFtIdentity};
  CHECK_TRUE(order == expected);
  while (link->service_slots() > 0) CHECK_TRUE(ok(link->queue_service(answer)));
  CHECK_TRUE(link->queue_service(answer) == Status::kFull);
  CHECK_EQUAL(1u, link->tx_dropped(TxClass::kService));
  CHECK_EQUAL(0, link->fault_bits() & kFaultBitTxDropped);
}
