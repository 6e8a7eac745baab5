#include "proto/messages.hpp"
#include "proto/e2e.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::proto;

TEST_GROUP(Messages){};

TEST(Messages, IdentifiersAreBasePlusNodeIdAndDoNotOverlapAcrossNodes) {
  for (std::uint8_t node = kMinNodeId; node <= kMaxNodeId; ++node) {
    for (const MessageInfo& m : kMessages) {
      MessageKind k;
      std::uint8_t n = 0;
      CHECK_TRUE(identify(m.base_id + node, node, k));
      CHECK_TRUE(k == m.kind);
      CHECK_TRUE(identify_any_node(m.base_id + node, k, n));
      CHECK_TRUE(k == m.kind);
      CHECK_EQUAL(node, n);
    }
  }
  MessageKind k;
  CHECK_FALSE(identify(0x101, 2, k));  // FT_MOTION of node 1 is not node 2's
  CHECK_FALSE(identify(0x100, 1, k));
}

TEST(Messages, PriorityOrderPutsFaultAndStopFirstAndTelemetryLast) {
  CHECK_TRUE(info(MessageKind::kFtFault).base_id < info(MessageKind::kFtStop).base_id);
  CHECK_TRUE(info(MessageKind::kFtStop).base_id < info(MessageKind::kFtMotion).base_id);
  CHECK_TRUE(info(MessageKind::kFtMotion).base_id < info(MessageKind::kFtStatus).base_id);
  CHECK_TRUE(info(MessageKind::kFtStatus).base_id < info(MessageKind::kFtWrenchForce).base_id);
  CHECK_TRUE(info(MessageKind::kRobotHeartbeat).base_id < info(MessageKind::kFtWrenchForce).base_id);
  for (std::size_t i = 1; i < kMessageCount; ++i) CHECK_TRUE(kMessages[i - 1].base_id < kMessages[i].base_id);
}

TEST(Messages, MotionRoundTripsOnEveryNode) {
  for (std::uint8_t node = kMinNodeId; node <= kMaxNodeId; ++node) {
    const FtMotion m{9, MotionPrimitive::kXMinusYPlus, MotionPhase::kRecovery, 100, 0xBEEF};
    CanFrame f;
    CHECK_TRUE(ok(encode(m, node, f)));
    CHECK_EQUAL(0x100u + node, f.id);
    FtMotion back{};
    CHECK_TRUE(decode(f, node, back) == DecodeResult::kOk);
    CHECK_EQUAL(9, back.counter);
    CHECK_TRUE(back.primitive == MotionPrimitive::kXMinusYPlus);
    CHECK_TRUE(back.phase == MotionPhase::kRecovery);
    CHECK_EQUAL(100, back.step);
    CHECK_EQUAL(0xBEEF, back.sequence);
  }
}

TEST(Messages, EncodeRefusesInvalidNodeCounterAndCodesAndLeavesOutputUnchanged) {
  CanFrame f;
  f.id = 0x55;
  const FtMotion good{0, MotionPrimitive::kZMinus, MotionPhase::kInsertion, 100, 1};
  CHECK_TRUE(encode(good, 0, f) == Status::kInvalidArgument);
  CHECK_TRUE(encode(good, 16, f) == Status::kInvalidArgument);
  FtMotion bad_counter = good;
  bad_counter.counter = 15;
  CHECK_TRUE(encode(bad_counter, 1, f) == Status::kInvalidArgument);
  FtMotion none = good;
  none.primitive = MotionPrimitive::kNone;
  CHECK_TRUE(encode(none, 1, f) == Status::kInvalidArgument);
  RobotCommand cmd{0, static_cast<RobotCommandCode>(0), 0, 0};
  CHECK_TRUE(encode(cmd, 1, f) == Status::kInvalidArgument);
  FtStatus st{BoardMode::kIdle, Zone::kNone, 201, 0, 0, 0};
  CHECK_TRUE(encode(st, 1, f) == Status::kInvalidArgument);
  CHECK_EQUAL(0x55u, f.id);
}

TEST(Messages, DecodeReportsUnknownIdWrongFormatWrongLengthAndBadCrcInThatOrder) {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotCommand{3, RobotCommandCode::kInsert, 1, 20000}, 1, f)));
  RobotCommand out{};
  CHECK_TRUE(decode(f, 2, out) == DecodeResult::kUnknownId);
  CanFrame ext = f;
  ext.extended = true;
  CHECK_TRUE(decode(ext, 1, out) == DecodeResult::kWrongFormat);
  CanFrame rtr = f;
  rtr.remote = true;
  CHECK_TRUE(decode(rtr, 1, out) == DecodeResult::kWrongFormat);
  CanFrame shorter = f;
  shorter.dlc = 7;
  CHECK_TRUE(decode(shorter, 1, out) == DecodeResult::kWrongLength);
  CanFrame corrupt = f;
  corrupt.data[6] ^= 0x10;
  CHECK_TRUE(decode(corrupt, 1, out) == DecodeResult::kBadCrc);
  CHECK_TRUE(decode(f, 1, out) == DecodeResult::kOk);
  CHECK_EQUAL(20000u, out.argument);
  CHECK_EQUAL(1, out.option);
}

TEST(Messages, WrenchTelemetryRoundsAndSaturates) {
  Wrench w;
  w.fx = 1.234f;
  w.fy = -500.0f;
  w.fz = 400.0f;
  w.mx = -0.0015f;
  w.my = 40.0f;
  w.mz = 0.0f / 0.0f;  // NaN
  const FtWrenchForce f = make_force(w, 7);
  CHECK_EQUAL(123, f.fx);
  CHECK_EQUAL(-32768, f.fy);
  CHECK_EQUAL(32767, f.fz);
  const FtWrenchTorque t = make_torque(w, 7);
  CHECK_EQUAL(-2, t.mx);
  CHECK_EQUAL(32767, t.my);
  CHECK_EQUAL(0, t.mz);
  CHECK_EQUAL(7, t.sample);
}

TEST(Messages, ToolOrientationOfWrongLengthIsRefused) {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotToolOrientation{0, 0, -16384}, 1, f)));
  RobotToolOrientation g{};
  CHECK_TRUE(decode(f, 1, g) == DecodeResult::kOk);
  CHECK_EQUAL(-16384, g.gz);
  CHECK_TRUE(ok(encode(RobotToolOrientation{0, 0, 8192}, 1, f)));  // length 0.5
  CHECK_TRUE(decode(f, 1, g) == DecodeResult::kBadValue);
  CHECK_TRUE(ok(encode(RobotToolOrientation{0, 0, 0}, 1, f)));
  CHECK_TRUE(decode(f, 1, g) == DecodeResult::kBadValue);
}

TEST(Messages, FaultCarriesItsCanopenEmcyClass) {
  CanFrame f;
  CHECK_TRUE(ok(encode(make_fault(FaultCode::kHeartbeatLost, 123), 1, f)));
  CHECK_EQUAL(0x81u, f.id);
  CHECK_EQUAL(0x30, f.data[0]);
  CHECK_EQUAL(0x81, f.data[1]);
  CHECK_EQUAL(0x11, f.data[2]);
  CHECK_EQUAL(1, f.data[3]);
  CHECK_EQUAL(123, f.data[4]);
}

TEST(Messages, DecodeAnyRefusesFramesOfOtherNodesAndForeignIds) {
  AnyMessage m{};
  CanFrame f;
  f.id = 0x7FF;
  CHECK_TRUE(decode_any(f, 1, m) == DecodeResult::kUnknownId);
  CHECK_TRUE(ok(encode(FtHeartbeat{kNmtOperational, BoardMode::kIdle, 5}, 3, f)));
  CHECK_TRUE(decode_any(f, 1, m) == DecodeResult::kUnknownId);
  CHECK_TRUE(decode_any(f, 3, m) == DecodeResult::kOk);
  CHECK_TRUE(m.kind == MessageKind::kFtHeartbeat);
  CHECK_EQUAL(5, m.heartbeat.uptime_s);
}

TEST(Messages, ProgressSitsBetweenTheRobotHeartbeatAndTheTelemetry) {
  CHECK_EQUAL(0x1B0u, info(MessageKind::kFtProgress).base_id);
  CHECK_TRUE(info(MessageKind::kRobotHeartbeat).base_id + kMaxNodeId < info(MessageKind::kFtProgress).base_id);
  CHECK_TRUE(info(MessageKind::kFtProgress).base_id + kMaxNodeId < info(MessageKind::kFtWrenchForce).base_id);
  MessageKind k;
  std::uint8_t node = 0;
  CHECK_TRUE(identify_any_node(0x1BF, k, node));
  CHECK_TRUE(k == MessageKind::kFtProgress);
  CHECK_EQUAL(15, node);
}

TEST(Messages, ProgressRoundTripsLittleEndianOnEveryNode) {
  const FtProgress m{300, 160, 1025, 140};
  for (std::uint8_t node = kMinNodeId; node <= kMaxNodeId; ++node) {
    CanFrame f;
    CHECK_TRUE(ok(encode(m, node, f)));
    CHECK_EQUAL(0x1B0u + node, f.id);
    CHECK_EQUAL(8, f.dlc);
    const std::uint8_t want[8] = {0x2C, 0x01, 0xA0, 0x00, 0x01, 0x04, 0x8C, 0x00};
    for (int i = 0; i < 8; ++i) CHECK_EQUAL(want[i], f.data[i]);
    AnyMessage any{};
    CHECK_TRUE(decode_any(f, node, any) == DecodeResult::kOk);
    CHECK_TRUE(any.kind == MessageKind::kFtProgress);
    CHECK_EQUAL(300, any.progress.motions);
    CHECK_EQUAL(160, any.progress.alignment_motions);
    CHECK_EQUAL(1025, any.progress.patterns_learned);
    CHECK_EQUAL(140, any.progress.z_minus_motions);
  }
}

TEST(Messages, ProgressWhoseMotionsAreNotAlignmentPlusZMinusIsRefused) {
  CanFrame f;
  f.id = 0x55;
  CHECK_TRUE(encode(FtProgress{10, 4, 0, 5}, 1, f) == Status::kInvalidArgument);
  CHECK_EQUAL(0x55u, f.id);
  CHECK_TRUE(encode(FtProgress{65535, 65535, 0, 1}, 1, f) == Status::kInvalidArgument);  // no wrap
  CHECK_TRUE(ok(encode(FtProgress{9, 4, 2, 5}, 1, f)));
  f.data[2] = 5;  // alignment 5 + Z- 5 != 9
  FtProgress out{};
  CHECK_TRUE(decode(f, 1, out) == DecodeResult::kBadValue);
  f.data[2] = 4;
  f.dlc = 7;
  CHECK_TRUE(decode(f, 1, out) == DecodeResult::kWrongLength);
}

// Protocol version 2 (docs/can-protocol.md, "Which version a frame is").
TEST(Messages, AVersionTwoHeartbeatCarriesTheVersionTheStrategyTheMonitorsAndTheConfiguration) {
  FtHeartbeat h{kNmtOperational, BoardMode::kInserting, 77};
  h.strategy = StrategyId::kContactFormation;
  h.monitors = 0x03;
  h.configuration = ConfigurationState::kConfigured;
  CanFrame f;
  CHECK_TRUE(ok(encode(h, 1, f)));
  CHECK_EQUAL(8, f.dlc);
  CHECK_EQUAL(kProtocolVersion, f.data[4]);
  FtHeartbeat back{};
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kOk);
  CHECK_EQUAL(2, back.protocol_version);
  CHECK_EQUAL(77, back.uptime_s);
  CHECK_TRUE(back.strategy == StrategyId::kContactFormation);
  CHECK_EQUAL(3, back.monitors);
  CHECK_TRUE(back.configuration == ConfigurationState::kConfigured);
}

TEST(Messages, AFourByteHeartbeatIsVersionOne) {
  FtHeartbeat h{kNmtOperational, BoardMode::kIdle, 9};
  h.protocol_version = 1;
  CanFrame f;
  CHECK_TRUE(ok(encode(h, 1, f)));
  CHECK_EQUAL(4, f.dlc);  // what a version-1 board sends
  FtHeartbeat back{};
  back.monitors = 0xFF;
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kOk);
  CHECK_EQUAL(1, back.protocol_version);
  CHECK_EQUAL(9, back.uptime_s);
  CHECK_EQUAL(0, back.monitors);
  CHECK_TRUE(back.strategy == StrategyId::kNeuralNetwork);
  // Any other length is still refused, and an 8-byte frame must say version 2 or later.
  f.dlc = 6;
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kWrongLength);
  CHECK_TRUE(ok(encode(FtHeartbeat{kNmtOperational, BoardMode::kIdle, 9}, 1, f)));
  f.data[4] = 1;
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kBadValue);
  f.data[4] = 2;
  f.data[7] = 2;  // configuration: 0 or 1
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kBadValue);
}

TEST(Messages, OnlyTheHeartbeatTakesAVersionOneLength) {
  for (const MessageInfo& m : kMessages) {
    if (m.kind == MessageKind::kFtHeartbeat) {
      CHECK_EQUAL(4, m.v1_dlc);
    } else {
      CHECK_EQUAL(0, m.v1_dlc);
    }
  }
}

// ---- image transfers ----------------------------------------------------------------------------

TEST(Messages, TransferCommandsCarryOnlyTheirOwnFields) {
  RobotTransfer begin{};
  begin.command = RobotTransferCommand::kBeginWrite;
  begin.kind = 3;
  begin.layout = 0x0102;
  begin.length = 0x0A0B0C0D;
  begin.crc = 0xFFFFFFFF;  // not a begin write field: neither sent nor read back
  begin.offset = 77;
  CanFrame f;
  CHECK_TRUE(ok(encode(begin, 2, f)));
  CHECK_EQUAL(0x602u, f.id);
  const std::uint8_t want[8] = {0x01, 3, 0x02, 0x01, 0x0D, 0x0C, 0x0B, 0x0A};
  MEMCMP_EQUAL(want, f.data, 8);
  RobotTransfer back{};
  CHECK_TRUE(decode(f, 2, back) == DecodeResult::kOk);
  CHECK_TRUE(back.command == RobotTransferCommand::kBeginWrite);
  CHECK_EQUAL(3, back.kind);
  CHECK_EQUAL(0x0102, back.layout);
  CHECK_EQUAL(0x0A0B0C0Du, back.length);
  CHECK_EQUAL(0u, back.crc);
  CHECK_EQUAL(0u, back.offset);
}

TEST(Messages, ARefusalCarriesItsReasonAndDetail) {
  FtTransfer r{};
  r.command = FtTransferCommand::kRefused;
  r.kind = 2;
  r.reason = TransferRefusal::kCrc;
  r.detail = 0xCBF43926;
  CanFrame f;
  CHECK_TRUE(ok(encode(r, 1, f)));
  CHECK_EQUAL(0x581u, f.id);
  const std::uint8_t want[8] = {0x44, 2, 4, 0, 0x26, 0x39, 0xF4, 0xCB};
  MEMCMP_EQUAL(want, f.data, 8);
  FtTransfer back{};
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kOk);
  CHECK_TRUE(back.reason == TransferRefusal::kCrc);
  CHECK_EQUAL(0xCBF43926u, back.detail);
  STRCMP_EQUAL("crc", to_string(back.reason));
  // Reasons run 1..9: 0 and 10 are refused both ways.
  for (const std::uint8_t bad : {std::uint8_t{0}, std::uint8_t{10}}) {
    r.reason = static_cast<TransferRefusal>(bad);
    CHECK_TRUE(encode(r, 1, f) == Status::kInvalidArgument);
    f.data[2] = bad;
    CHECK_TRUE(decode(f, 1, back) == DecodeResult::kBadValue);
  }
}

TEST(Messages, TransferEncodersRefuseUnknownCommandsAndLongSequences) {
  CanFrame f;
  f.id = 0x55;
  RobotTransfer robot{};
  robot.command = static_cast<RobotTransferCommand>(7);
  CHECK_TRUE(encode(robot, 1, f) == Status::kInvalidArgument);
  robot.command = static_cast<RobotTransferCommand>(0x85);  // a segment is kData plus its sequence
  CHECK_TRUE(encode(robot, 1, f) == Status::kInvalidArgument);
  robot.command = RobotTransferCommand::kData;
  robot.sequence = 0x80;
  CHECK_TRUE(encode(robot, 1, f) == Status::kInvalidArgument);
  FtTransfer board{};
  board.command = static_cast<FtTransferCommand>(0x47);
  CHECK_TRUE(encode(board, 1, f) == Status::kInvalidArgument);
  CHECK_EQUAL(0x55u, f.id);  // unchanged
}

TEST(Messages, ADataSegmentCarriesItsSequenceInByteZero) {
  RobotTransfer seg{};
  seg.command = RobotTransferCommand::kData;
  seg.sequence = 0x7F;
  for (std::uint8_t i = 0; i < kSegmentBytes; ++i) seg.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  CanFrame f;
  CHECK_TRUE(ok(encode(seg, 1, f)));
  CHECK_EQUAL(0xFF, f.data[0]);
  CHECK_EQUAL(0xA6, f.data[7]);
  RobotTransfer back{};
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kOk);
  CHECK_TRUE(back.command == RobotTransferCommand::kData);
  CHECK_EQUAL(0x7F, back.sequence);
  MEMCMP_EQUAL(seg.data, back.data, kSegmentBytes);
  STRCMP_EQUAL("data", to_string(static_cast<RobotTransferCommand>(f.data[0])));
  CHECK_EQUAL(5, segment_sequence(128 + 5));
}

TEST(Messages, PoseFramesCarryTheSampleNumberBesideTheCounterAndSignExtendPositions) {
  const RobotPoseXy xy{7, 13, -kPoseMaxMicrometres, 1234567};
  CanFrame f;
  CHECK_TRUE(ok(encode(xy, 3, f)));
  CHECK_EQUAL(0x153u, f.id);
  CHECK_EQUAL(0xD7, f.data[1]);  // sample 13 in bits 4-7, counter 7 in bits 0-3
  CHECK_TRUE(e2e_crc_ok(f));
  RobotPoseXy back{};
  CHECK_TRUE(decode(f, 3, back) == DecodeResult::kOk);
  CHECK_EQUAL(7, back.counter);
  CHECK_EQUAL(13, back.sample);
  CHECK_EQUAL(-kPoseMaxMicrometres, back.x_um);
  CHECK_EQUAL(1234567, back.y_um);

  const RobotPoseRotation r{0, 15, -32768, 32767, -1};
  CHECK_TRUE(ok(encode(r, 1, f)));
  RobotPoseRotation rb{};
  CHECK_TRUE(decode(f, 1, rb) == DecodeResult::kOk);
  CHECK_EQUAL(15, rb.sample);
  CHECK_EQUAL(-32768, rb.roll_cdeg);
  CHECK_EQUAL(32767, rb.pitch_cdeg);
  CHECK_EQUAL(-1, rb.yaw_cdeg);
}

TEST(Messages, PoseEncodersRefuseWhatTheFrameCannotCarry) {
  CanFrame f;
  CHECK_TRUE(encode(RobotPoseXy{0, 0, kPoseMaxMicrometres + 1, 0}, 1, f) == Status::kInvalidArgument);
  CHECK_TRUE(encode(RobotPoseZ{0, 0, -kPoseMaxMicrometres - 1}, 1, f) == Status::kInvalidArgument);
  CHECK_TRUE(encode(RobotPoseZ{0, 16, 0}, 1, f) == Status::kInvalidArgument);   // sample 0..15
  CHECK_TRUE(encode(RobotPoseZ{15, 0, 0}, 1, f) == Status::kInvalidArgument);   // counter 0..14
}

TEST(Messages, PoseZWithBytesFiveToSevenSetIsRefused) {
  CanFrame f;
  CHECK_TRUE(ok(encode(RobotPoseZ{2, 4, -5000}, 1, f)));
  RobotPoseZ z{};
  CHECK_TRUE(decode(f, 1, z) == DecodeResult::kOk);
  CHECK_EQUAL(-5000, z.z_um);
  f.data[6] = 1;
  e2e_protect(f, 2);
  CHECK_TRUE(decode(f, 1, z) == DecodeResult::kBadValue);
}

TEST(Messages, IdentityRowsCarryOnlyTheirOwnFieldsAndRowsAboveThreeAreRefused) {
  FtIdentity id{};
  id.row = 1;
  id.firmware_major = 9;  // not row 1's: not carried
  for (std::size_t i = 0; i < kCommitBytes; ++i) id.commit[i] = static_cast<std::uint8_t>(0xA0 + i);
  CanFrame f;
  CHECK_TRUE(ok(encode(id, 1, f)));
  CHECK_EQUAL(0x1E1u, f.id);
  CHECK_EQUAL(1, f.data[0]);
  CHECK_EQUAL(0xA0, f.data[1]);
  CHECK_EQUAL(0xA6, f.data[7]);
  FtIdentity back{};
  back.firmware_major = 77;
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kOk);
  CHECK_EQUAL(0, back.firmware_major);
  CHECK_EQUAL(0xA3, back.commit[3]);

  id = FtIdentity{};
  id.row = 3;
  id.image_count = 2;
  id.max_sector_erases = 9999;
  CHECK_TRUE(ok(encode(id, 1, f)));
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kOk);
  CHECK_EQUAL(2, back.image_count);
  CHECK_EQUAL(9999u, back.max_sector_erases);

  id.row = 4;
  CHECK_TRUE(encode(id, 1, f) == Status::kInvalidArgument);
  f.data[0] = 4;
  CHECK_TRUE(decode(f, 1, back) == DecodeResult::kBadValue);
}
