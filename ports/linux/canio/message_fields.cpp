#include "canio/message_fields.hpp"

#include <cstring>
#include <stdexcept>

namespace ftskill::canio {
namespace {

using K = proto::MessageKind;

const char* primitive_text(std::int64_t v) {
  return is_valid_primitive(static_cast<std::uint8_t>(v)) ? to_string(static_cast<MotionPrimitive>(v)) : nullptr;
}
// The DBC's name of a code (proto::to_string, the one spelling); nullptr for a value without one.
template <typename Code>
const char* code_text(std::int64_t v) {
  if (v < 0 || v > 255) return nullptr;
  const char* name = proto::to_string(static_cast<Code>(v));
  return std::strcmp(name, "invalid") == 0 ? nullptr : name;
}
const char* command_text(std::int64_t v) { return code_text<proto::RobotCommandCode>(v); }
const char* mode_text(std::int64_t v) { return code_text<proto::BoardMode>(v); }
const char* zone_text(std::int64_t v) { return code_text<proto::Zone>(v); }
const char* reason_text(std::int64_t v) { return code_text<proto::StopReason>(v); }
const char* phase_text(std::int64_t v) { return code_text<proto::MotionPhase>(v); }
const char* fault_text(std::int64_t v) { return code_text<proto::FaultCode>(v); }
const char* result_text(std::int64_t v) { return code_text<proto::AckResult>(v); }
const char* strategy_text(std::int64_t v) { return code_text<proto::StrategyId>(v); }
const char* configuration_text(std::int64_t v) { return code_text<proto::ConfigurationState>(v); }

FieldValue field(const char* name, std::int64_t raw, double factor = 1.0, const char* text = nullptr) {
  return FieldValue{name, raw, static_cast<double>(raw) * factor, text};
}

// A transfer message's multiplexor (byte 0): the command, or 0x80 | sequence for a data segment.
template <typename Transfer>
std::int64_t transfer_command(const Transfer& t) {
  return t.command == decltype(t.command)::kData ? (proto::kSegmentFlag | t.sequence) : static_cast<std::uint8_t>(t.command);
}
template <typename Transfer>
void set_transfer_command(Transfer& t, std::int64_t v) {
  const bool data = v >= proto::kSegmentFlag && v <= 0xFF;
  t.command = data ? decltype(t.command)::kData : static_cast<decltype(t.command)>(v);
  t.sequence = data ? static_cast<std::uint8_t>(v & proto::kSequenceMask) : 0;
}

// The multiplexor and the signals of its command, in DBC order; a data segment's bytes are not
// DBC signals (docs/ftskill.dbc's comment on the message), so it shows only the command.
std::vector<FieldValue> fields_of(const proto::FtTransfer& t) {
  using C = proto::FtTransferCommand;
  const std::int64_t command = transfer_command(t);
  std::vector<FieldValue> f{field("Command", command, 1.0, code_text<C>(command))};
  switch (t.command) {
    case C::kBeginAccepted:
      f.insert(f.end(), {field("AcceptedKind", t.kind), field("AcceptedLayout", t.layout), field("AcceptedLength", t.length)});
      break;
    case C::kAcknowledgement: f.insert(f.end(), {field("AckKind", t.kind), field("AckOffset", t.offset)}); break;
    case C::kCommitted: f.insert(f.end(), {field("CommittedKind", t.kind), field("CommittedCrc32", t.crc)}); break;
    case C::kRefused:
      f.insert(f.end(), {field("RefusedKind", t.kind),
                         field("RefusedReason", static_cast<std::int64_t>(t.reason), 1.0,
                               code_text<proto::TransferRefusal>(static_cast<std::int64_t>(t.reason))),
                         field("RefusedDetail", t.detail)});
      break;
    case C::kListEntry:
      f.insert(f.end(), {field("EntryKind", t.kind), field("EntryLayout", t.layout), field("EntryLength", t.length)});
      break;
    case C::kListEntryCrc: f.insert(f.end(), {field("EntryCrcKind", t.kind), field("EntryCrc32", t.crc)}); break;
    case C::kData: break;
  }
  return f;
}

std::vector<FieldValue> fields_of(const proto::RobotTransfer& t) {
  using C = proto::RobotTransferCommand;
  const std::int64_t command = transfer_command(t);
  std::vector<FieldValue> f{field("Command", command, 1.0, code_text<C>(command))};
  switch (t.command) {
    case C::kBeginWrite:
      f.insert(f.end(), {field("WriteKind", t.kind), field("WriteLayout", t.layout), field("WriteLength", t.length)});
      break;
    case C::kEndWrite: f.insert(f.end(), {field("EndKind", t.kind), field("EndCrc32", t.crc)}); break;
    case C::kAbort: f.push_back(field("AbortKind", t.kind)); break;
    case C::kBeginRead: f.push_back(field("ReadKind", t.kind)); break;
    case C::kWhereAmI: f.insert(f.end(), {field("WhereKind", t.kind), field("WhereOffset", t.offset)}); break;
    case C::kList:
    case C::kData: break;
  }
  return f;
}

bool set_field(proto::FtTransfer& t, const std::string& n, std::int64_t v) {
  if (n == "Command") set_transfer_command(t, v);
  else if (n == "AcceptedKind" || n == "AckKind" || n == "CommittedKind" || n == "RefusedKind" || n == "EntryKind" ||
           n == "EntryCrcKind") t.kind = static_cast<std::uint8_t>(v);
  else if (n == "AcceptedLayout" || n == "EntryLayout") t.layout = static_cast<std::uint16_t>(v);
  else if (n == "AcceptedLength" || n == "EntryLength") t.length = static_cast<std::uint32_t>(v);
  else if (n == "AckOffset") t.offset = static_cast<std::uint32_t>(v);
  else if (n == "CommittedCrc32" || n == "EntryCrc32") t.crc = static_cast<std::uint32_t>(v);
  else if (n == "RefusedReason") t.reason = static_cast<proto::TransferRefusal>(v);
  else if (n == "RefusedDetail") t.detail = static_cast<std::uint32_t>(v);
  else return false;
  return true;
}

bool set_field(proto::RobotTransfer& t, const std::string& n, std::int64_t v) {
  if (n == "Command") set_transfer_command(t, v);
  else if (n == "WriteKind" || n == "EndKind" || n == "AbortKind" || n == "ReadKind" || n == "WhereKind") t.kind = static_cast<std::uint8_t>(v);
  else if (n == "WriteLayout") t.layout = static_cast<std::uint16_t>(v);
  else if (n == "WriteLength") t.length = static_cast<std::uint32_t>(v);
  else if (n == "EndCrc32") t.crc = static_cast<std::uint32_t>(v);
  else if (n == "WhereOffset") t.offset = static_cast<std::uint32_t>(v);
  else return false;
  return true;
}

// FT_IDENTITY: the row (multiplexor) and the signals of that row, in DBC order.
std::int64_t commit_value(const proto::FtIdentity& m) {
  std::int64_t v = 0;
  for (std::size_t i = proto::kCommitBytes; i-- > 0;) v = (v << 8) | m.commit[i];
  return v;
}
std::vector<FieldValue> fields_of(const proto::FtIdentity& m) {
  static constexpr const char* kRowNames[] = {"firmware", "commit", "configuration", "images"};
  std::vector<FieldValue> f{field("Row", m.row, 1.0, m.row < proto::kIdentityRows ? kRowNames[m.row] : nullptr)};
  switch (m.row) {
    case 0:
      f.insert(f.end(), {field("FirmwareMajor", m.firmware_major), field("FirmwareMinor", m.firmware_minor),
                         field("FirmwarePatch", m.firmware_patch), field("ProtocolVersion", m.protocol_version),
                         field("NodeId", m.node_id),
                         field("Strategy", static_cast<std::int64_t>(m.strategy), 1.0,
                               strategy_text(static_cast<std::int64_t>(m.strategy))),
                         field("Monitors", m.monitors)});
      break;
    case 1: f.push_back(field("Commit", commit_value(m))); break;
    case 2:
      f.insert(f.end(), {field("ConfigurationFlags", m.configuration_flags),
                         field("ConfigurationLayout", m.configuration_layout),
                         field("ConfigurationCrc32", m.configuration_crc)});
      break;
    default:
      f.insert(f.end(), {field("ImageCount", m.image_count), field("MaxSectorErases", m.max_sector_erases)});
      break;
  }
  return f;
}
bool set_field(proto::FtIdentity& m, const std::string& n, std::int64_t v) {
  if (n == "Row") m.row = static_cast<std::uint8_t>(v);
  else if (n == "FirmwareMajor") m.firmware_major = static_cast<std::uint8_t>(v);
  else if (n == "FirmwareMinor") m.firmware_minor = static_cast<std::uint8_t>(v);
  else if (n == "FirmwarePatch") m.firmware_patch = static_cast<std::uint8_t>(v);
  else if (n == "ProtocolVersion") m.protocol_version = static_cast<std::uint8_t>(v);
  else if (n == "NodeId") m.node_id = static_cast<std::uint8_t>(v);
  else if (n == "Strategy") m.strategy = static_cast<proto::StrategyId>(v);
  else if (n == "Monitors") m.monitors = static_cast<std::uint8_t>(v);
  else if (n == "Commit") {
    for (std::size_t i = 0; i < proto::kCommitBytes; ++i) m.commit[i] = static_cast<std::uint8_t>(v >> (8 * i));
  } else if (n == "ConfigurationFlags") m.configuration_flags = static_cast<std::uint8_t>(v);
  else if (n == "ConfigurationLayout") m.configuration_layout = static_cast<std::uint16_t>(v);
  else if (n == "ConfigurationCrc32") m.configuration_crc = static_cast<std::uint32_t>(v);
  else if (n == "ImageCount") m.image_count = static_cast<std::uint8_t>(v);
  else if (n == "MaxSectorErases") m.max_sector_erases = static_cast<std::uint32_t>(v);
  else return false;
  return true;
}

}  // namespace

std::vector<FieldValue> fields_of(const proto::AnyMessage& m) {
  switch (m.kind) {
    case K::kFtFault:
      return {field("EmcyCode", m.fault.emcy_code), field("ErrorRegister", m.fault.error_register),
              field("FaultCode", static_cast<std::int64_t>(m.fault.fault_code), 1.0,
                    fault_text(static_cast<std::int64_t>(m.fault.fault_code))),
              field("FaultData", m.fault.fault_data)};
    case K::kFtStop:
      return {field("Counter", m.stop.counter),
              field("Reason", static_cast<std::int64_t>(m.stop.reason), 1.0, reason_text(static_cast<std::int64_t>(m.stop.reason))),
              field("FaultCode", static_cast<std::int64_t>(m.stop.fault_code), 1.0,
                    fault_text(static_cast<std::int64_t>(m.stop.fault_code))),
              field("LastSequence", m.stop.last_sequence)};
    case K::kRobotCommand:
      return {field("Counter", m.command.counter),
              field("Command", static_cast<std::int64_t>(m.command.command), 1.0,
                    command_text(static_cast<std::int64_t>(m.command.command))),
              field("Option", m.command.option), field("Argument", m.command.argument)};
    case K::kFtMotion:
      return {field("Counter", m.motion.counter),
              field("Primitive", static_cast<std::int64_t>(m.motion.primitive), 1.0,
                    primitive_text(static_cast<std::int64_t>(m.motion.primitive))),
              field("Phase", static_cast<std::int64_t>(m.motion.phase), 1.0, phase_text(static_cast<std::int64_t>(m.motion.phase))),
              field("Step", m.motion.step), field("Sequence", m.motion.sequence)};
    case K::kRobotMotionAck:
      return {field("Sequence", m.ack.sequence),
              field("Result", static_cast<std::int64_t>(m.ack.result), 1.0, result_text(static_cast<std::int64_t>(m.ack.result)))};
    case K::kRobotPoseXy:
      return {field("Counter", m.pose_xy.counter), field("Sample", m.pose_xy.sample), field("X", m.pose_xy.x_um),
              field("Y", m.pose_xy.y_um)};
    case K::kRobotPoseZ:
      return {field("Counter", m.pose_z.counter), field("Sample", m.pose_z.sample), field("Z", m.pose_z.z_um)};
    case K::kRobotPoseRotation:
      return {field("Counter", m.pose_rotation.counter), field("Sample", m.pose_rotation.sample),
              field("Roll", m.pose_rotation.roll_cdeg, 0.01), field("Pitch", m.pose_rotation.pitch_cdeg, 0.01),
              field("Yaw", m.pose_rotation.yaw_cdeg, 0.01)};
    case K::kRobotToolOrientation:
      return {field("Gx", m.orientation.gx, 1.0 / 16384), field("Gy", m.orientation.gy, 1.0 / 16384),
              field("Gz", m.orientation.gz, 1.0 / 16384)};
    case K::kFtStatus:
      return {field("Mode", static_cast<std::int64_t>(m.status.mode), 1.0, mode_text(static_cast<std::int64_t>(m.status.mode))),
              field("Zone", static_cast<std::int64_t>(m.status.zone), 1.0, zone_text(static_cast<std::int64_t>(m.status.zone))),
              field("Progress", m.status.progress_half_percent, 0.5), field("PkbCount", m.status.pkb_count),
              field("EkbCount", m.status.ekb_count), field("FaultBits", m.status.fault_bits)};
    case K::kRobotHeartbeat:
      return {field("RobotState", m.robot_heartbeat.robot_state), field("Alive", m.robot_heartbeat.alive)};
    case K::kFtProgress:
      return {field("Motions", m.progress.motions), field("AlignmentMotions", m.progress.alignment_motions),
              field("PatternsLearned", m.progress.patterns_learned), field("ZMinusMotions", m.progress.z_minus_motions)};
    case K::kFtMonitor:
      return {field("Monitor", m.monitor.monitor), field("Flags", m.monitor.flags), field("UnitX", m.monitor.unit_x),
              field("UnitY", m.monitor.unit_y), field("Label", m.monitor.label),
              field("Distance", m.monitor.distance, 1.0 / 4096), field("Sequence", m.monitor.sequence)};
    case K::kFtIdentity: return fields_of(m.identity);
    case K::kFtWrenchForce:
      return {field("Fx", m.force.fx, 0.01), field("Fy", m.force.fy, 0.01), field("Fz", m.force.fz, 0.01),
              field("Sample", m.force.sample)};
    case K::kFtWrenchTorque:
      return {field("Mx", m.torque.mx, 0.001), field("My", m.torque.my, 0.001), field("Mz", m.torque.mz, 0.001),
              field("Sample", m.torque.sample)};
    case K::kFtTransfer: return fields_of(m.transfer);
    case K::kRobotTransfer: return fields_of(m.robot_transfer);
    case K::kFtHeartbeat:
      return {field("NmtState", m.heartbeat.nmt_state),
              field("Mode", static_cast<std::int64_t>(m.heartbeat.mode), 1.0, mode_text(static_cast<std::int64_t>(m.heartbeat.mode))),
              field("UptimeS", m.heartbeat.uptime_s),
              field("ProtocolVersion", m.heartbeat.protocol_version),
              field("Strategy", static_cast<std::int64_t>(m.heartbeat.strategy), 1.0,
                    strategy_text(static_cast<std::int64_t>(m.heartbeat.strategy))),
              field("Monitors", m.heartbeat.monitors),
              field("Configuration", static_cast<std::int64_t>(m.heartbeat.configuration), 1.0,
                    configuration_text(static_cast<std::int64_t>(m.heartbeat.configuration)))};
  }
  return {};
}

proto::AnyMessage message_from_fields(proto::MessageKind kind, const std::vector<std::pair<std::string, std::int64_t>>& values) {
  proto::AnyMessage m{};
  m.kind = kind;
  for (const auto& nv : values) {
    const std::string& n = nv.first;
    const std::int64_t v = nv.second;
    bool known = true;
    switch (kind) {
      case K::kFtFault:
        if (n == "EmcyCode") m.fault.emcy_code = static_cast<std::uint16_t>(v);
        else if (n == "ErrorRegister") m.fault.error_register = static_cast<std::uint8_t>(v);
        else if (n == "FaultCode") m.fault.fault_code = static_cast<proto::FaultCode>(v);
        else if (n == "FaultData") m.fault.fault_data = static_cast<std::uint32_t>(v);
        else known = false;
        break;
      case K::kFtStop:
        if (n == "Counter") m.stop.counter = static_cast<std::uint8_t>(v);
        else if (n == "Reason") m.stop.reason = static_cast<proto::StopReason>(v);
        else if (n == "FaultCode") m.stop.fault_code = static_cast<proto::FaultCode>(v);
        else if (n == "LastSequence") m.stop.last_sequence = static_cast<std::uint16_t>(v);
        else known = false;
        break;
      case K::kRobotCommand:
        if (n == "Counter") m.command.counter = static_cast<std::uint8_t>(v);
        else if (n == "Command") m.command.command = static_cast<proto::RobotCommandCode>(v);
        else if (n == "Option") m.command.option = static_cast<std::uint8_t>(v);
        else if (n == "Argument") m.command.argument = static_cast<std::uint32_t>(v);
        else known = false;
        break;
      case K::kFtMotion:
        if (n == "Counter") m.motion.counter = static_cast<std::uint8_t>(v);
        else if (n == "Primitive") m.motion.primitive = static_cast<MotionPrimitive>(v);
        else if (n == "Phase") m.motion.phase = static_cast<proto::MotionPhase>(v);
        else if (n == "Step") m.motion.step = static_cast<std::uint16_t>(v);
        else if (n == "Sequence") m.motion.sequence = static_cast<std::uint16_t>(v);
        else known = false;
        break;
      case K::kRobotMotionAck:
        if (n == "Sequence") m.ack.sequence = static_cast<std::uint16_t>(v);
        else if (n == "Result") m.ack.result = static_cast<proto::AckResult>(v);
        else known = false;
        break;
      case K::kRobotPoseXy:
        if (n == "Counter") m.pose_xy.counter = static_cast<std::uint8_t>(v);
        else if (n == "Sample") m.pose_xy.sample = static_cast<std::uint8_t>(v);
        else if (n == "X") m.pose_xy.x_um = static_cast<std::int32_t>(v);
        else if (n == "Y") m.pose_xy.y_um = static_cast<std::int32_t>(v);
        else known = false;
        break;
      case K::kRobotPoseZ:
        if (n == "Counter") m.pose_z.counter = static_cast<std::uint8_t>(v);
        else if (n == "Sample") m.pose_z.sample = static_cast<std::uint8_t>(v);
        else if (n == "Z") m.pose_z.z_um = static_cast<std::int32_t>(v);
        else known = false;
        break;
      case K::kRobotPoseRotation:
        if (n == "Counter") m.pose_rotation.counter = static_cast<std::uint8_t>(v);
        else if (n == "Sample") m.pose_rotation.sample = static_cast<std::uint8_t>(v);
        else if (n == "Roll") m.pose_rotation.roll_cdeg = static_cast<std::int16_t>(v);
        else if (n == "Pitch") m.pose_rotation.pitch_cdeg = static_cast<std::int16_t>(v);
        else if (n == "Yaw") m.pose_rotation.yaw_cdeg = static_cast<std::int16_t>(v);
        else known = false;
        break;
      case K::kRobotToolOrientation:
        if (n == "Gx") m.orientation.gx = static_cast<std::int16_t>(v);
        else if (n == "Gy") m.orientation.gy = static_cast<std::int16_t>(v);
        else if (n == "Gz") m.orientation.gz = static_cast<std::int16_t>(v);
        else known = false;
        break;
      case K::kFtStatus:
        if (n == "Mode") m.status.mode = static_cast<proto::BoardMode>(v);
        else if (n == "Zone") m.status.zone = static_cast<proto::Zone>(v);
        else if (n == "Progress") m.status.progress_half_percent = static_cast<std::uint8_t>(v);
        else if (n == "PkbCount") m.status.pkb_count = static_cast<std::uint8_t>(v);
        else if (n == "EkbCount") m.status.ekb_count = static_cast<std::uint16_t>(v);
        else if (n == "FaultBits") m.status.fault_bits = static_cast<std::uint16_t>(v);
        else known = false;
        break;
      case K::kRobotHeartbeat:
        if (n == "RobotState") m.robot_heartbeat.robot_state = static_cast<std::uint8_t>(v);
        else if (n == "Alive") m.robot_heartbeat.alive = static_cast<std::uint8_t>(v);
        else known = false;
        break;
      case K::kFtProgress:
        if (n == "Motions") m.progress.motions = static_cast<std::uint16_t>(v);
        else if (n == "AlignmentMotions") m.progress.alignment_motions = static_cast<std::uint16_t>(v);
        else if (n == "PatternsLearned") m.progress.patterns_learned = static_cast<std::uint16_t>(v);
        else if (n == "ZMinusMotions") m.progress.z_minus_motions = static_cast<std::uint16_t>(v);
        else known = false;
        break;
      case K::kFtMonitor:
        if (n == "Monitor") m.monitor.monitor = static_cast<std::uint8_t>(v);
        else if (n == "Flags") m.monitor.flags = static_cast<std::uint8_t>(v);
        else if (n == "UnitX") m.monitor.unit_x = static_cast<std::uint8_t>(v);
        else if (n == "UnitY") m.monitor.unit_y = static_cast<std::uint8_t>(v);
        else if (n == "Label") m.monitor.label = static_cast<std::uint8_t>(v);
        else if (n == "Distance") m.monitor.distance = static_cast<std::uint16_t>(v);
        else if (n == "Sequence") m.monitor.sequence = static_cast<std::uint8_t>(v);
        else known = false;
        break;
      case K::kFtIdentity: known = set_field(m.identity, n, v); break;
      case K::kFtWrenchForce:
        if (n == "Fx") m.force.fx = static_cast<std::int16_t>(v);
        else if (n == "Fy") m.force.fy = static_cast<std::int16_t>(v);
        else if (n == "Fz") m.force.fz = static_cast<std::int16_t>(v);
        else if (n == "Sample") m.force.sample = static_cast<std::uint16_t>(v);
        else known = false;
        break;
      case K::kFtWrenchTorque:
        if (n == "Mx") m.torque.mx = static_cast<std::int16_t>(v);
        else if (n == "My") m.torque.my = static_cast<std::int16_t>(v);
        else if (n == "Mz") m.torque.mz = static_cast<std::int16_t>(v);
        else if (n == "Sample") m.torque.sample = static_cast<std::uint16_t>(v);
        else known = false;
        break;
      case K::kFtTransfer: known = set_field(m.transfer, n, v); break;
      case K::kRobotTransfer: known = set_field(m.robot_transfer, n, v); break;
      case K::kFtHeartbeat:
        if (n == "NmtState") m.heartbeat.nmt_state = static_cast<std::uint8_t>(v);
        else if (n == "Mode") m.heartbeat.mode = static_cast<proto::BoardMode>(v);
        else if (n == "UptimeS") m.heartbeat.uptime_s = static_cast<std::uint16_t>(v);
        else if (n == "ProtocolVersion") m.heartbeat.protocol_version = static_cast<std::uint8_t>(v);
        else if (n == "Strategy") m.heartbeat.strategy = static_cast<proto::StrategyId>(v);
        else if (n == "Monitors") m.heartbeat.monitors = static_cast<std::uint8_t>(v);
        else if (n == "Configuration") m.heartbeat.configuration = static_cast<proto::ConfigurationState>(v);
        else known = false;
        break;
    }
    if (!known) throw std::invalid_argument(std::string("no field '") + n + "' in " + proto::info(kind).name);
  }
  return m;
}

bool kind_from_name(const std::string& name, proto::MessageKind& out) {
  for (const proto::MessageInfo& i : proto::kMessages) {
    if (name == i.name) {
      out = i.kind;
      return true;
    }
  }
  return false;
}

}  // namespace ftskill::canio
