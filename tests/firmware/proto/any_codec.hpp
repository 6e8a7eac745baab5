// tests/firmware/proto/any_codec.hpp — test-side view of every message as named fields, so tests
// can drive the codec by the DBC's signal names. The names are the DBC's; the accessors are the
// structs of firmware/proto/messages.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "proto/messages.hpp"

namespace ftskill::test {

struct FieldAccess {
  std::function<std::int64_t(const proto::AnyMessage&)> get;
  std::function<void(proto::AnyMessage&, std::int64_t)> set;
};
using FieldTable = std::map<std::string, FieldAccess>;

#define FTSKILL_FIELD(member, field, type)                                                         \
  FieldAccess {                                                                                    \
    [](const proto::AnyMessage& m) { return static_cast<std::int64_t>(m.member.field); },          \
        [](proto::AnyMessage& m, std::int64_t v) { m.member.field = static_cast<type>(v); }        \
  }

// The multiplexor of a transfer message: byte 0 is the command, or 0x80 | sequence for a data segment.
template <typename Message, typename Command>
FieldAccess transfer_command(Message proto::AnyMessage::*member) {
  return FieldAccess{[member](const proto::AnyMessage& m) {
                       const Message& t = m.*member;
                       return static_cast<std::int64_t>(t.command == Command::kData ? (proto::kSegmentFlag | t.sequence)
                                                                                    : static_cast<std::uint8_t>(t.command));
                     },
                     [member](proto::AnyMessage& m, std::int64_t v) {
                       Message& t = m.*member;
                       const bool data = (v & proto::kSegmentFlag) != 0;
                       t.command = data ? Command::kData : static_cast<Command>(v);
                       t.sequence = data ? static_cast<std::uint8_t>(v & proto::kSequenceMask) : 0;
                     }};
}

// FT_IDENTITY's commit: 7 bytes in order, as the DBC's little-endian 56-bit signal.
inline FieldAccess commit_field() {
  return FieldAccess{[](const proto::AnyMessage& m) {
                       std::int64_t v = 0;
                       for (std::size_t i = proto::kCommitBytes; i-- > 0;) v = (v << 8) | m.identity.commit[i];
                       return v;
                     },
                     [](proto::AnyMessage& m, std::int64_t v) {
                       for (std::size_t i = 0; i < proto::kCommitBytes; ++i) {
                         m.identity.commit[i] = static_cast<std::uint8_t>(v >> (8 * i));
                       }
                     }};
}

// Signal name -> field, per message kind. "Crc" is not a field (computed by the encoder).
inline const std::map<proto::MessageKind, FieldTable>& field_tables() {
  using K = proto::MessageKind;
  static const std::map<K, FieldTable> tables = {
      {K::kFtFault,
       {{"EmcyCode", FTSKILL_FIELD(fault, emcy_code, std::uint16_t)},
        {"ErrorRegister", FTSKILL_FIELD(fault, error_register, std::uint8_t)},
        {"FaultCode", FTSKILL_FIELD(fault, fault_code, proto::FaultCode)},
        {"FaultData", FTSKILL_FIELD(fault, fault_data, std::uint32_t)}}},
      {K::kFtStop,
       {{"Counter", FTSKILL_FIELD(stop, counter, std::uint8_t)},
        {"Reason", FTSKILL_FIELD(stop, reason, proto::StopReason)},
        {"FaultCode", FTSKILL_FIELD(stop, fault_code, proto::FaultCode)},
        {"LastSequence", FTSKILL_FIELD(stop, last_sequence, std::uint16_t)}}},
      {K::kRobotCommand,
       {{"Counter", FTSKILL_FIELD(command, counter, std::uint8_t)},
        {"Command", FTSKILL_FIELD(command, command, proto::RobotCommandCode)},
        {"Option", FTSKILL_FIELD(command, option, std::uint8_t)},
        {"Argument", FTSKILL_FIELD(command, argument, std::uint32_t)}}},
      {K::kFtMotion,
       {{"Counter", FTSKILL_FIELD(motion, counter, std::uint8_t)},
        {"Primitive", FTSKILL_FIELD(motion, primitive, MotionPrimitive)},
        {"Phase", FTSKILL_FIELD(motion, phase, proto::MotionPhase)},
        {"Step", FTSKILL_FIELD(motion, step, std::uint16_t)},
        {"Sequence", FTSKILL_FIELD(motion, sequence, std::uint16_t)}}},
      {K::kRobotMotionAck,
       {{"Sequence", FTSKILL_FIELD(ack, sequence, std::uint16_t)},
        {"Result", FTSKILL_FIELD(ack, result, proto::AckResult)}}},
      {K::kRobotPoseXy,
       {{"Counter", FTSKILL_FIELD(pose_xy, counter, std::uint8_t)},
        {"Sample", FTSKILL_FIELD(pose_xy, sample, std::uint8_t)},
        {"X", FTSKILL_FIELD(pose_xy, x_um, std::int32_t)},
        {"Y", FTSKILL_FIELD(pose_xy, y_um, std::int32_t)}}},
      {K::kRobotPoseZ,
       {{"Counter", FTSKILL_FIELD(pose_z, counter, std::uint8_t)},
        {"Sample", FTSKILL_FIELD(pose_z, sample, std::uint8_t)},
        {"Z", FTSKILL_FIELD(pose_z, z_um, std::int32_t)}}},
      {K::kRobotPoseRotation,
       {{"Counter", FTSKILL_FIELD(pose_rotation, counter, std::uint8_t)},
        {"Sample", FTSKILL_FIELD(pose_rotation, sample, std::uint8_t)},
        {"Roll", FTSKILL_FIELD(pose_rotation, roll_cdeg, std::int16_t)},
        {"Pitch", FTSKILL_FIELD(pose_rotation, pitch_cdeg, std::int16_t)},
        {"Yaw", FTSKILL_FIELD(pose_rotation, yaw_cdeg, std::int16_t)}}},
      {K::kRobotToolOrientation,
       {{"Gx", FTSKILL_FIELD(orientation, gx, std::int16_t)},
        {"Gy", FTSKILL_FIELD(orientation, gy, std::int16_t)},
        {"Gz", FTSKILL_FIELD(orientation, gz, std::int16_t)}}},
      {K::kFtStatus,
       {{"Mode", FTSKILL_FIELD(status, mode, proto::BoardMode)},
        {"Zone", FTSKILL_FIELD(status, zone, proto::Zone)},
        {"Progress", FTSKILL_FIELD(status, progress_half_percent, std::uint8_t)},
        {"PkbCount", FTSKILL_FIELD(status, pkb_count, std::uint8_t)},
        {"EkbCount", FTSKILL_FIELD(status, ekb_count, std::uint16_t)},
        {"FaultBits", FTSKILL_FIELD(status, fault_bits, std::uint16_t)}}},
      {K::kRobotHeartbeat,
       {{"RobotState", FTSKILL_FIELD(robot_heartbeat, robot_state, std::uint8_t)},
        {"Alive", FTSKILL_FIELD(robot_heartbeat, alive, std::uint8_t)}}},
      {K::kFtProgress,
       {{"Motions", FTSKILL_FIELD(progress, motions, std::uint16_t)},
        {"AlignmentMotions", FTSKILL_FIELD(progress, alignment_motions, std::uint16_t)},
        {"PatternsLearned", FTSKILL_FIELD(progress, patterns_learned, std::uint16_t)},
        {"ZMinusMotions", FTSKILL_FIELD(progress, z_minus_motions, std::uint16_t)}}},
      {K::kFtMonitor,
       {{"Monitor", FTSKILL_FIELD(monitor, monitor, std::uint8_t)},
        {"Flags", FTSKILL_FIELD(monitor, flags, std::uint8_t)},
        {"UnitX", FTSKILL_FIELD(monitor, unit_x, std::uint8_t)},
        {"UnitY", FTSKILL_FIELD(monitor, unit_y, std::uint8_t)},
        {"Label", FTSKILL_FIELD(monitor, label, std::uint8_t)},
        {"Distance", FTSKILL_FIELD(monitor, distance, std::uint16_t)},
        {"Sequence", FTSKILL_FIELD(monitor, sequence, std::uint8_t)}}},
      {K::kFtIdentity,
       {{"Row", FTSKILL_FIELD(identity, row, std::uint8_t)},
        {"FirmwareMajor", FTSKILL_FIELD(identity, firmware_major, std::uint8_t)},
        {"FirmwareMinor", FTSKILL_FIELD(identity, firmware_minor, std::uint8_t)},
        {"FirmwarePatch", FTSKILL_FIELD(identity, firmware_patch, std::uint8_t)},
        {"ProtocolVersion", FTSKILL_FIELD(identity, protocol_version, std::uint8_t)},
        {"NodeId", FTSKILL_FIELD(identity, node_id, std::uint8_t)},
        {"Strategy", FTSKILL_FIELD(identity, strategy, proto::StrategyId)},
        {"Monitors", FTSKILL_FIELD(identity, monitors, std::uint8_t)},
        {"Commit", commit_field()},
        {"ConfigurationFlags", FTSKILL_FIELD(identity, configuration_flags, std::uint8_t)},
        {"ConfigurationLayout", FTSKILL_FIELD(identity, configuration_layout, std::uint16_t)},
        {"ConfigurationCrc32", FTSKILL_FIELD(identity, configuration_crc, std::uint32_t)},
        {"ImageCount", FTSKILL_FIELD(identity, image_count, std::uint8_t)},
        {"MaxSectorErases", FTSKILL_FIELD(identity, max_sector_erases, std::uint32_t)}}},
      {K::kFtWrenchForce,
       {{"Fx", FTSKILL_FIELD(force, fx, std::int16_t)},
        {"Fy", FTSKILL_FIELD(force, fy, std::int16_t)},
        {"Fz", FTSKILL_FIELD(force, fz, std::int16_t)},
        {"Sample", FTSKILL_FIELD(force, sample, std::uint16_t)}}},
      {K::kFtWrenchTorque,
       {{"Mx", FTSKILL_FIELD(torque, mx, std::int16_t)},
        {"My", FTSKILL_FIELD(torque, my, std::int16_t)},
        {"Mz", FTSKILL_FIELD(torque, mz, std::int16_t)},
        {"Sample", FTSKILL_FIELD(torque, sample, std::uint16_t)}}},
      {K::kFtTransfer,
       {{"Command", transfer_command<proto::FtTransfer, proto::FtTransferCommand>(&proto::AnyMessage::transfer)},
        {"AcceptedKind", FTSKILL_FIELD(transfer, kind, std::uint8_t)},
        {"AcceptedLayout", FTSKILL_FIELD(transfer, layout, std::uint16_t)},
        {"AcceptedLength", FTSKILL_FIELD(transfer, length, std::uint32_t)},
        {"AckKind", FTSKILL_FIELD(transfer, kind, std::uint8_t)},
        {"AckOffset", FTSKILL_FIELD(transfer, offset, std::uint32_t)},
        {"CommittedKind", FTSKILL_FIELD(transfer, kind, std::uint8_t)},
        {"CommittedCrc32", FTSKILL_FIELD(transfer, crc, std::uint32_t)},
        {"RefusedKind", FTSKILL_FIELD(transfer, kind, std::uint8_t)},
        {"RefusedReason", FTSKILL_FIELD(transfer, reason, proto::TransferRefusal)},
        {"RefusedDetail", FTSKILL_FIELD(transfer, detail, std::uint32_t)},
        {"EntryKind", FTSKILL_FIELD(transfer, kind, std::uint8_t)},
        {"EntryLayout", FTSKILL_FIELD(transfer, layout, std::uint16_t)},
        {"EntryLength", FTSKILL_FIELD(transfer, length, std::uint32_t)},
        {"EntryCrcKind", FTSKILL_FIELD(transfer, kind, std::uint8_t)},
        {"EntryCrc32", FTSKILL_FIELD(transfer, crc, std::uint32_t)}}},
      {K::kRobotTransfer,
       {{"Command", transfer_command<proto::RobotTransfer, proto::RobotTransferCommand>(&proto::AnyMessage::robot_transfer)},
        {"WriteKind", FTSKILL_FIELD(robot_transfer, kind, std::uint8_t)},
        {"WriteLayout", FTSKILL_FIELD(robot_transfer, layout, std::uint16_t)},
        {"WriteLength", FTSKILL_FIELD(robot_transfer, length, std::uint32_t)},
        {"EndKind", FTSKILL_FIELD(robot_transfer, kind, std::uint8_t)},
        {"EndCrc32", FTSKILL_FIELD(robot_transfer, crc, std::uint32_t)},
        {"AbortKind", FTSKILL_FIELD(robot_transfer, kind, std::uint8_t)},
        {"ReadKind", FTSKILL_FIELD(robot_transfer, kind, std::uint8_t)},
        {"WhereKind", FTSKILL_FIELD(robot_transfer, kind, std::uint8_t)},
        {"WhereOffset", FTSKILL_FIELD(robot_transfer, offset, std::uint32_t)}}},
      {K::kFtHeartbeat,
       {{"NmtState", FTSKILL_FIELD(heartbeat, nmt_state, std::uint8_t)},
        {"Mode", FTSKILL_FIELD(heartbeat, mode, proto::BoardMode)},
        {"UptimeS", FTSKILL_FIELD(heartbeat, uptime_s, std::uint16_t)},
        {"ProtocolVersion", FTSKILL_FIELD(heartbeat, protocol_version, std::uint8_t)},
        {"Strategy", FTSKILL_FIELD(heartbeat, strategy, proto::StrategyId)},
        {"Monitors", FTSKILL_FIELD(heartbeat, monitors, std::uint8_t)},
        {"Configuration", FTSKILL_FIELD(heartbeat, configuration, proto::ConfigurationState)}}},
  };
  return tables;
}
#undef FTSKILL_FIELD

}  // namespace ftskill::test
