#include "proto/messages.hpp"

#include "core/bytes.hpp"
#include "proto/e2e.hpp"

namespace ftskill::proto {
namespace {

std::int16_t get_s16(const std::uint8_t* p) { return static_cast<std::int16_t>(get_le16(p)); }

// A zeroed frame with the id and length of message k; false for an invalid node id.
bool start(MessageKind k, std::uint8_t node_id, CanFrame& f) {
  if (!valid_node_id(node_id)) return false;
  f = CanFrame{};
  f.id = can_id(k, node_id);
  f.dlc = info(k).dlc;
  return true;
}

// Identifier, format, length and (E2E messages) CRC checks shared by every decoder.
DecodeResult check_frame(const CanFrame& f, MessageKind k, std::uint8_t node_id) {
  if (!valid_node_id(node_id) || f.id != can_id(k, node_id)) return DecodeResult::kUnknownId;
  if (f.extended || f.remote) return DecodeResult::kWrongFormat;
  if (f.dlc != info(k).dlc && (info(k).v1_dlc == 0 || f.dlc != info(k).v1_dlc)) return DecodeResult::kWrongLength;
  if (info(k).e2e) {
    if (!e2e_crc_ok(f)) return DecodeResult::kBadCrc;
    if (e2e_counter(f) > kMaxE2eCounter) return DecodeResult::kBadValue;
  }
  return DecodeResult::kOk;
}

bool valid_robot_transfer(RobotTransferCommand c) {
  return c == RobotTransferCommand::kData ||
         (c >= RobotTransferCommand::kBeginWrite && c <= RobotTransferCommand::kWhereAmI);
}
bool valid_ft_transfer(FtTransferCommand c) {
  return c == FtTransferCommand::kData || (c >= FtTransferCommand::kBeginAccepted && c <= FtTransferCommand::kListEntryCrc);
}

// A transfer frame's byte 0: the command, or kSegmentFlag for every data segment.
std::uint8_t transfer_command(const CanFrame& f) { return (f.data[0] & kSegmentFlag) ? kSegmentFlag : f.data[0]; }
void put_segment(CanFrame& f, std::uint8_t sequence, const std::uint8_t* data) {
  f.data[0] = static_cast<std::uint8_t>(kSegmentFlag | sequence);
  for (std::size_t i = 0; i < kSegmentBytes; ++i) f.data[1 + i] = data[i];
}
void get_segment(const CanFrame& f, std::uint8_t& sequence, std::uint8_t* data) {
  sequence = static_cast<std::uint8_t>(f.data[0] & kSequenceMask);
  for (std::size_t i = 0; i < kSegmentBytes; ++i) data[i] = f.data[1 + i];
}

std::int16_t saturate_s16(float x) {
  if (!(x == x)) return 0;  // NaN
  if (x >= 32767.0f) return 32767;
  if (x <= -32768.0f) return -32768;
  return static_cast<std::int16_t>(x >= 0.0f ? x + 0.5f : x - 0.5f);
}

}  // namespace

bool identify(std::uint32_t id, std::uint8_t node_id, MessageKind& out) {
  if (!valid_node_id(node_id)) return false;
  for (const MessageInfo& m : kMessages) {
    if (id == static_cast<std::uint32_t>(m.base_id) + node_id) {
      out = m.kind;
      return true;
    }
  }
  return false;
}

bool identify_any_node(std::uint32_t id, MessageKind& kind, std::uint8_t& node_id) {
  for (const MessageInfo& m : kMessages) {
    if (id > m.base_id && id <= static_cast<std::uint32_t>(m.base_id) + kMaxNodeId) {
      kind = m.kind;
      node_id = static_cast<std::uint8_t>(id - m.base_id);
      return true;
    }
  }
  return false;
}

const char* to_string(DecodeResult r) {
  switch (r) {
    case DecodeResult::kOk: return "ok";
    case DecodeResult::kUnknownId: return "unknown id";
    case DecodeResult::kWrongFormat: return "wrong format";
    case DecodeResult::kWrongLength: return "wrong length";
    case DecodeResult::kBadCrc: return "bad crc";
    case DecodeResult::kBadValue: return "bad value";
  }
  return "invalid";
}

namespace {

// Value tables in wire order (docs/ftskill.dbc VAL_); index = the code on the wire.
constexpr const char* kFaultCodeNames[kFaultCodeCount] = {
    "none",           "heartbeat lost",  "ack timeout",  "motion failed", "bus off",
    "force overload", "torque overload", "sensor fault", "artmap full",   "knowledge base corrupt",
    "contract violation", "tx overflow", "unknown contact state",
    // version 2
    "merit limit", "motion refused", "no contact", "acquisition timeout", "motion budget", "monitor unknown state",
    "monitor timing alarm"};
constexpr const char* kStopReasonNames[kStopReasonCount] = {
    "robot command", "insertion complete", "fault", "heartbeat lost", "ack timeout", "overload", "sensor fault",
    "unknown contact state", "acquisition complete", "monitor"};
constexpr const char* kCommandNames[] = {"acquire knowledge base", "insert", "monitor", "stop", "tare",
                                         "clear knowledge base", "reposition done", "select strategy",
                                         "monitors", "identify"};  // codes 1..10
constexpr const char* kBoardModeNames[kBoardModeCount] = {
    "idle", "acquiring knowledge base", "inserting", "monitoring", "stopped", "fault", "taring"};
constexpr const char* kAckResultNames[] = {"done", "failed"};
constexpr const char* kStrategyNames[kStrategyIdCount] = {"neural network", "contact formation", "rigid impedance",
                                                          "fuzzy stiffness", "stiffness policy"};
constexpr const char* kConfigurationNames[] = {"development defaults", "configured"};
constexpr const char* kRobotTransferNames[] = {"begin write", "end write", "abort",
                                               "begin read",  "list",      "where am I"};  // 0x01..0x06
constexpr const char* kFtTransferNames[] = {"begin accepted", "acknowledgement", "committed",
                                            "refused",        "list entry",      "list entry crc"};  // 0x41..0x46
constexpr const char* kRefusalNames[kTransferRefusalCount] = {
    "unknown kind", "layout version", "size", "crc", "configuration mismatch", "busy", "store full",
    "out of sequence", "not authenticated"};  // 1..9

template <std::size_t N>
const char* name_of(const char* const (&names)[N], std::size_t code) {
  return code < N ? names[code] : "invalid";
}

}  // namespace

const char* to_string(FaultCode c) { return name_of(kFaultCodeNames, static_cast<std::size_t>(c)); }
const char* to_string(StopReason r) { return name_of(kStopReasonNames, static_cast<std::size_t>(r)); }
const char* to_string(RobotCommandCode c) {
  const auto code = static_cast<std::uint8_t>(c);
  return is_valid_command(code) ? kCommandNames[code - 1] : "invalid";
}
const char* to_string(BoardMode m) { return name_of(kBoardModeNames, static_cast<std::size_t>(m)); }
const char* to_string(AckResult r) { return name_of(kAckResultNames, static_cast<std::size_t>(r)); }
const char* to_string(StrategyId s) { return name_of(kStrategyNames, static_cast<std::size_t>(s)); }
const char* to_string(ConfigurationState c) { return name_of(kConfigurationNames, static_cast<std::size_t>(c)); }
const char* to_string(RobotTransferCommand c) {
  const auto code = static_cast<std::uint8_t>(c);
  if (code & kSegmentFlag) return "data";
  return code == 0 ? "invalid" : name_of(kRobotTransferNames, code - 1u);
}
const char* to_string(FtTransferCommand c) {
  const auto code = static_cast<std::uint8_t>(c);
  if (code & kSegmentFlag) return "data";
  return code < 0x41 ? "invalid" : name_of(kFtTransferNames, code - 0x41u);
}
const char* to_string(TransferRefusal r) {
  const auto code = static_cast<std::uint8_t>(r);
  return is_valid_refusal(code) ? kRefusalNames[code - 1] : "invalid";
}

FtWrenchForce make_force(const Wrench& w, std::uint16_t sample) {
  return FtWrenchForce{saturate_s16(w.fx / kForceLsbNewton), saturate_s16(w.fy / kForceLsbNewton),
                       saturate_s16(w.fz / kForceLsbNewton), sample};
}
FtWrenchTorque make_torque(const Wrench& w, std::uint16_t sample) {
  return FtWrenchTorque{saturate_s16(w.mx / kTorqueLsbNewtonMetre), saturate_s16(w.my / kTorqueLsbNewtonMetre),
                        saturate_s16(w.mz / kTorqueLsbNewtonMetre), sample};
}

// ---- encoders -----------------------------------------------------------------------------------

Status encode(const FtFault& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (static_cast<std::uint8_t>(m.fault_code) >= kFaultCodeCount || !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  put_le16(&f.data[0], m.emcy_code);
  f.data[2] = m.error_register;
  f.data[3] = static_cast<std::uint8_t>(m.fault_code);
  put_le32(&f.data[4], m.fault_data);
  out = f;
  return Status::kOk;
}

Status encode(const FtStop& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (m.counter > kMaxE2eCounter || static_cast<std::uint8_t>(m.reason) >= kStopReasonCount ||
      static_cast<std::uint8_t>(m.fault_code) >= kFaultCodeCount || !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[2] = static_cast<std::uint8_t>(m.reason);
  f.data[3] = static_cast<std::uint8_t>(m.fault_code);
  put_le16(&f.data[4], m.last_sequence);
  e2e_protect(f, m.counter);
  out = f;
  return Status::kOk;
}

Status encode(const RobotCommand& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (m.counter > kMaxE2eCounter || !is_valid_command(static_cast<std::uint8_t>(m.command)) ||
      !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[2] = static_cast<std::uint8_t>(m.command);
  f.data[3] = m.option;
  put_le32(&f.data[4], m.argument);
  e2e_protect(f, m.counter);
  out = f;
  return Status::kOk;
}

Status encode(const FtMotion& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (m.counter > kMaxE2eCounter || !is_valid_primitive(static_cast<std::uint8_t>(m.primitive)) ||
      static_cast<std::uint8_t>(m.phase) >= kMotionPhaseCount || !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[2] = static_cast<std::uint8_t>(m.primitive);
  f.data[3] = static_cast<std::uint8_t>(m.phase);
  put_le16(&f.data[4], m.step);
  put_le16(&f.data[6], m.sequence);
  e2e_protect(f, m.counter);
  out = f;
  return Status::kOk;
}

Status encode(const RobotMotionAck& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (static_cast<std::uint8_t>(m.result) > 1 || !start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  put_le16(&f.data[0], m.sequence);
  f.data[2] = static_cast<std::uint8_t>(m.result);
  out = f;
  return Status::kOk;
}

namespace {
// A signed 24-bit field (pose positions), little-endian.
void put_s24(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  p[0] = static_cast<std::uint8_t>(u);
  p[1] = static_cast<std::uint8_t>(u >> 8);
  p[2] = static_cast<std::uint8_t>(u >> 16);
}
std::int32_t get_s24(const std::uint8_t* p) {
  const std::uint32_t u = p[0] | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16);
  return static_cast<std::int32_t>(u ^ 0x800000u) - 0x800000;  // sign-extend bit 23
}
bool valid_position(std::int32_t um) { return um >= -kPoseMaxMicrometres && um <= kPoseMaxMicrometres; }
// The pose frames' common start: id, counter and sample number checked; the sample in byte 1's high nibble.
bool start_pose(MessageKind k, std::uint8_t counter, std::uint8_t sample, std::uint8_t node_id, CanFrame& f) {
  if (counter > kMaxE2eCounter || sample >= kPoseSampleCount || !start(k, node_id, f)) return false;
  f.data[1] = static_cast<std::uint8_t>(sample << 4);
  return true;
}
std::uint8_t pose_sample(const CanFrame& f) { return static_cast<std::uint8_t>(f.data[1] >> 4); }
}  // namespace

Status encode(const RobotPoseXy& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!valid_position(m.x_um) || !valid_position(m.y_um) || !start_pose(m.kKind, m.counter, m.sample, node_id, f)) {
    return Status::kInvalidArgument;
  }
  put_s24(&f.data[2], m.x_um);
  put_s24(&f.data[5], m.y_um);
  e2e_protect(f, m.counter);
  out = f;
  return Status::kOk;
}

Status encode(const RobotPoseZ& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!valid_position(m.z_um) || !start_pose(m.kKind, m.counter, m.sample, node_id, f)) return Status::kInvalidArgument;
  put_s24(&f.data[2], m.z_um);
  e2e_protect(f, m.counter);
  out = f;
  return Status::kOk;
}

Status encode(const RobotPoseRotation& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!start_pose(m.kKind, m.counter, m.sample, node_id, f)) return Status::kInvalidArgument;
  put_le16(&f.data[2], static_cast<std::uint16_t>(m.roll_cdeg));
  put_le16(&f.data[4], static_cast<std::uint16_t>(m.pitch_cdeg));
  put_le16(&f.data[6], static_cast<std::uint16_t>(m.yaw_cdeg));
  e2e_protect(f, m.counter);
  out = f;
  return Status::kOk;
}

Status encode(const RobotToolOrientation& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  put_le16(&f.data[0], static_cast<std::uint16_t>(m.gx));
  put_le16(&f.data[2], static_cast<std::uint16_t>(m.gy));
  put_le16(&f.data[4], static_cast<std::uint16_t>(m.gz));
  out = f;
  return Status::kOk;
}

Status encode(const FtStatus& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (static_cast<std::uint8_t>(m.mode) >= kBoardModeCount || static_cast<std::uint8_t>(m.zone) >= kZoneCount ||
      m.progress_half_percent > 200 || !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[0] = static_cast<std::uint8_t>(m.mode);
  f.data[1] = static_cast<std::uint8_t>(m.zone);
  f.data[2] = m.progress_half_percent;
  f.data[3] = m.pkb_count;
  put_le16(&f.data[4], m.ekb_count);
  put_le16(&f.data[6], m.fault_bits);
  out = f;
  return Status::kOk;
}

Status encode(const FtProgress& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (static_cast<std::uint32_t>(m.alignment_motions) + m.z_minus_motions != m.motions ||
      !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  put_le16(&f.data[0], m.motions);
  put_le16(&f.data[2], m.alignment_motions);
  put_le16(&f.data[4], m.patterns_learned);
  put_le16(&f.data[6], m.z_minus_motions);
  out = f;
  return Status::kOk;
}

Status encode(const FtIdentity& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (m.row >= kIdentityRows || !start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  f.data[0] = m.row;
  switch (m.row) {
    case 0:
      f.data[1] = m.firmware_major;
      f.data[2] = m.firmware_minor;
      f.data[3] = m.firmware_patch;
      f.data[4] = m.protocol_version;
      f.data[5] = m.node_id;
      f.data[6] = static_cast<std::uint8_t>(m.strategy);
      f.data[7] = m.monitors;
      break;
    case 1:
      for (std::size_t i = 0; i < kCommitBytes; ++i) f.data[1 + i] = m.commit[i];
      break;
    case 2:
      f.data[1] = m.configuration_flags;
      put_le16(&f.data[2], m.configuration_layout);
      put_le32(&f.data[4], m.configuration_crc);
      break;
    default:
      f.data[1] = m.image_count;
      put_le32(&f.data[4], m.max_sector_erases);
      break;
  }
  out = f;
  return Status::kOk;
}

Status encode(const FtMonitor& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if ((m.flags & ~kMonitorFlagMask) != 0 || !start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  f.data[0] = m.monitor;
  f.data[1] = m.flags;
  f.data[2] = m.unit_x;
  f.data[3] = m.unit_y;
  f.data[4] = m.label;
  put_le16(&f.data[5], m.distance);
  f.data[7] = m.sequence;
  out = f;
  return Status::kOk;
}

Status encode(const RobotHeartbeat& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  f.data[0] = m.robot_state;
  f.data[1] = m.alive;
  out = f;
  return Status::kOk;
}

Status encode(const FtWrenchForce& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  put_le16(&f.data[0], static_cast<std::uint16_t>(m.fx));
  put_le16(&f.data[2], static_cast<std::uint16_t>(m.fy));
  put_le16(&f.data[4], static_cast<std::uint16_t>(m.fz));
  put_le16(&f.data[6], m.sample);
  out = f;
  return Status::kOk;
}

Status encode(const FtWrenchTorque& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!start(m.kKind, node_id, f)) return Status::kInvalidArgument;
  put_le16(&f.data[0], static_cast<std::uint16_t>(m.mx));
  put_le16(&f.data[2], static_cast<std::uint16_t>(m.my));
  put_le16(&f.data[4], static_cast<std::uint16_t>(m.mz));
  put_le16(&f.data[6], m.sample);
  out = f;
  return Status::kOk;
}

// The transfer messages: byte 0 says which fields follow (messages.hpp, RobotTransfer / FtTransfer).
Status encode(const FtTransfer& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!valid_ft_transfer(m.command) || m.sequence > kSequenceMask ||
      (m.command == FtTransferCommand::kRefused && !is_valid_refusal(static_cast<std::uint8_t>(m.reason))) ||
      !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[0] = static_cast<std::uint8_t>(m.command);
  switch (m.command) {
    case FtTransferCommand::kData: put_segment(f, m.sequence, m.data); break;
    case FtTransferCommand::kBeginAccepted:
    case FtTransferCommand::kListEntry:
      f.data[1] = m.kind;
      put_le16(&f.data[2], m.layout);
      put_le32(&f.data[4], m.length);
      break;
    case FtTransferCommand::kAcknowledgement:
      f.data[1] = m.kind;
      put_le32(&f.data[4], m.offset);
      break;
    case FtTransferCommand::kCommitted:
    case FtTransferCommand::kListEntryCrc:
      f.data[1] = m.kind;
      put_le32(&f.data[4], m.crc);
      break;
    case FtTransferCommand::kRefused:
      f.data[1] = m.kind;
      f.data[2] = static_cast<std::uint8_t>(m.reason);
      put_le32(&f.data[4], m.detail);
      break;
  }
  out = f;
  return Status::kOk;
}

Status encode(const RobotTransfer& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (!valid_robot_transfer(m.command) || m.sequence > kSequenceMask || !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[0] = static_cast<std::uint8_t>(m.command);
  switch (m.command) {
    case RobotTransferCommand::kData: put_segment(f, m.sequence, m.data); break;
    case RobotTransferCommand::kBeginWrite:
      f.data[1] = m.kind;
      put_le16(&f.data[2], m.layout);
      put_le32(&f.data[4], m.length);
      break;
    case RobotTransferCommand::kEndWrite:
      f.data[1] = m.kind;
      put_le32(&f.data[4], m.crc);
      break;
    case RobotTransferCommand::kWhereAmI:
      f.data[1] = m.kind;
      put_le32(&f.data[4], m.offset);
      break;
    case RobotTransferCommand::kAbort:
    case RobotTransferCommand::kBeginRead: f.data[1] = m.kind; break;
    case RobotTransferCommand::kList: break;
  }
  out = f;
  return Status::kOk;
}

Status encode(const FtHeartbeat& m, std::uint8_t node_id, CanFrame& out) {
  CanFrame f;
  if (static_cast<std::uint8_t>(m.mode) >= kBoardModeCount || m.protocol_version == 0 ||
      static_cast<std::uint8_t>(m.configuration) > 1 || !start(m.kKind, node_id, f)) {
    return Status::kInvalidArgument;
  }
  f.data[0] = m.nmt_state;
  f.data[1] = static_cast<std::uint8_t>(m.mode);
  put_le16(&f.data[2], m.uptime_s);
  if (m.protocol_version == 1) {
    f.dlc = info(m.kKind).v1_dlc;
  } else {
    f.data[4] = m.protocol_version;
    f.data[5] = static_cast<std::uint8_t>(m.strategy);
    f.data[6] = m.monitors;
    f.data[7] = static_cast<std::uint8_t>(m.configuration);
  }
  out = f;
  return Status::kOk;
}

// ---- decoders -----------------------------------------------------------------------------------

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtFault& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[3] >= kFaultCodeCount) return DecodeResult::kBadValue;
  out.emcy_code = get_le16(&f.data[0]);
  out.error_register = f.data[2];
  out.fault_code = static_cast<FaultCode>(f.data[3]);
  out.fault_data = get_le32(&f.data[4]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtStop& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[2] >= kStopReasonCount || f.data[3] >= kFaultCodeCount) return DecodeResult::kBadValue;
  out.counter = e2e_counter(f);
  out.reason = static_cast<StopReason>(f.data[2]);
  out.fault_code = static_cast<FaultCode>(f.data[3]);
  out.last_sequence = get_le16(&f.data[4]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotCommand& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (!is_valid_command(f.data[2])) return DecodeResult::kBadValue;
  out.counter = e2e_counter(f);
  out.command = static_cast<RobotCommandCode>(f.data[2]);
  out.option = f.data[3];
  out.argument = get_le32(&f.data[4]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtMotion& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (!is_valid_primitive(f.data[2]) || f.data[3] >= kMotionPhaseCount) return DecodeResult::kBadValue;
  out.counter = e2e_counter(f);
  out.primitive = static_cast<MotionPrimitive>(f.data[2]);
  out.phase = static_cast<MotionPhase>(f.data[3]);
  out.step = get_le16(&f.data[4]);
  out.sequence = get_le16(&f.data[6]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotMotionAck& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[2] > 1) return DecodeResult::kBadValue;
  out.sequence = get_le16(&f.data[0]);
  out.result = static_cast<AckResult>(f.data[2]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotPoseXy& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  out.counter = e2e_counter(f);
  out.sample = pose_sample(f);
  const std::int32_t x = get_s24(&f.data[2]);
  const std::int32_t y = get_s24(&f.data[5]);
  if (!valid_position(x) || !valid_position(y)) return DecodeResult::kBadValue;
  out.x_um = x;
  out.y_um = y;
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotPoseZ& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  const std::int32_t z = get_s24(&f.data[2]);
  if (f.data[5] != 0 || f.data[6] != 0 || f.data[7] != 0 || !valid_position(z)) return DecodeResult::kBadValue;
  out.counter = e2e_counter(f);
  out.sample = pose_sample(f);
  out.z_um = z;
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotPoseRotation& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  out.counter = e2e_counter(f);
  out.sample = pose_sample(f);
  out.roll_cdeg = get_s16(&f.data[2]);
  out.pitch_cdeg = get_s16(&f.data[4]);
  out.yaw_cdeg = get_s16(&f.data[6]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotToolOrientation& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  const std::int32_t x = get_s16(&f.data[0]);
  const std::int32_t y = get_s16(&f.data[2]);
  const std::int32_t z = get_s16(&f.data[4]);
  // |g|^2 in Q28; 0.9^2 = 0.81 and 1.1^2 = 1.21 of 2^28.
  const std::int64_t norm2 = static_cast<std::int64_t>(x) * x + static_cast<std::int64_t>(y) * y +
                             static_cast<std::int64_t>(z) * z;
  constexpr std::int64_t kOne = std::int64_t{1} << 28;
  if (norm2 < kOne * 81 / 100 || norm2 > kOne * 121 / 100) return DecodeResult::kBadValue;
  out.gx = static_cast<std::int16_t>(x);
  out.gy = static_cast<std::int16_t>(y);
  out.gz = static_cast<std::int16_t>(z);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtStatus& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[0] >= kBoardModeCount || f.data[1] >= kZoneCount || f.data[2] > 200) return DecodeResult::kBadValue;
  out.mode = static_cast<BoardMode>(f.data[0]);
  out.zone = static_cast<Zone>(f.data[1]);
  out.progress_half_percent = f.data[2];
  out.pkb_count = f.data[3];
  out.ekb_count = get_le16(&f.data[4]);
  out.fault_bits = get_le16(&f.data[6]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtProgress& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  const std::uint16_t motions = get_le16(&f.data[0]);
  const std::uint16_t alignment = get_le16(&f.data[2]);
  const std::uint16_t z_minus = get_le16(&f.data[6]);
  if (static_cast<std::uint32_t>(alignment) + z_minus != motions) return DecodeResult::kBadValue;
  out.motions = motions;
  out.alignment_motions = alignment;
  out.patterns_learned = get_le16(&f.data[4]);
  out.z_minus_motions = z_minus;
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtIdentity& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[0] >= kIdentityRows) return DecodeResult::kBadValue;
  FtIdentity m{};
  m.row = f.data[0];
  switch (m.row) {
    case 0:
      m.firmware_major = f.data[1];
      m.firmware_minor = f.data[2];
      m.firmware_patch = f.data[3];
      m.protocol_version = f.data[4];
      m.node_id = f.data[5];
      m.strategy = static_cast<StrategyId>(f.data[6]);
      m.monitors = f.data[7];
      break;
    case 1:
      for (std::size_t i = 0; i < kCommitBytes; ++i) m.commit[i] = f.data[1 + i];
      break;
    case 2:
      m.configuration_flags = f.data[1];
      m.configuration_layout = get_le16(&f.data[2]);
      m.configuration_crc = get_le32(&f.data[4]);
      break;
    default:
      m.image_count = f.data[1];
      m.max_sector_erases = get_le32(&f.data[4]);
      break;
  }
  out = m;
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtMonitor& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if ((f.data[1] & ~kMonitorFlagMask) != 0) return DecodeResult::kBadValue;
  out.monitor = f.data[0];
  out.flags = f.data[1];
  out.unit_x = f.data[2];
  out.unit_y = f.data[3];
  out.label = f.data[4];
  out.distance = get_le16(&f.data[5]);
  out.sequence = f.data[7];
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotHeartbeat& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[0] > 3) return DecodeResult::kBadValue;
  out.robot_state = f.data[0];
  out.alive = f.data[1];
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtWrenchForce& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  out.fx = get_s16(&f.data[0]);
  out.fy = get_s16(&f.data[2]);
  out.fz = get_s16(&f.data[4]);
  out.sample = get_le16(&f.data[6]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtWrenchTorque& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  out.mx = get_s16(&f.data[0]);
  out.my = get_s16(&f.data[2]);
  out.mz = get_s16(&f.data[4]);
  out.sample = get_le16(&f.data[6]);
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtTransfer& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  const auto command = static_cast<FtTransferCommand>(transfer_command(f));
  if (!valid_ft_transfer(command)) return DecodeResult::kBadValue;
  if (command == FtTransferCommand::kRefused && !is_valid_refusal(f.data[2])) return DecodeResult::kBadValue;
  FtTransfer m{};
  m.command = command;
  switch (command) {
    case FtTransferCommand::kData: get_segment(f, m.sequence, m.data); break;
    case FtTransferCommand::kBeginAccepted:
    case FtTransferCommand::kListEntry:
      m.kind = f.data[1];
      m.layout = get_le16(&f.data[2]);
      m.length = get_le32(&f.data[4]);
      break;
    case FtTransferCommand::kAcknowledgement:
      m.kind = f.data[1];
      m.offset = get_le32(&f.data[4]);
      break;
    case FtTransferCommand::kCommitted:
    case FtTransferCommand::kListEntryCrc:
      m.kind = f.data[1];
      m.crc = get_le32(&f.data[4]);
      break;
    case FtTransferCommand::kRefused:
      m.kind = f.data[1];
      m.reason = static_cast<TransferRefusal>(f.data[2]);
      m.detail = get_le32(&f.data[4]);
      break;
  }
  out = m;
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotTransfer& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  const auto command = static_cast<RobotTransferCommand>(transfer_command(f));
  if (!valid_robot_transfer(command)) return DecodeResult::kBadValue;
  RobotTransfer m{};
  m.command = command;
  switch (command) {
    case RobotTransferCommand::kData: get_segment(f, m.sequence, m.data); break;
    case RobotTransferCommand::kBeginWrite:
      m.kind = f.data[1];
      m.layout = get_le16(&f.data[2]);
      m.length = get_le32(&f.data[4]);
      break;
    case RobotTransferCommand::kEndWrite:
      m.kind = f.data[1];
      m.crc = get_le32(&f.data[4]);
      break;
    case RobotTransferCommand::kWhereAmI:
      m.kind = f.data[1];
      m.offset = get_le32(&f.data[4]);
      break;
    case RobotTransferCommand::kAbort:
    case RobotTransferCommand::kBeginRead: m.kind = f.data[1]; break;
    case RobotTransferCommand::kList: break;
  }
  out = m;
  return DecodeResult::kOk;
}

DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtHeartbeat& out) {
  const DecodeResult r = check_frame(f, out.kKind, node_id);
  if (r != DecodeResult::kOk) return r;
  if (f.data[1] >= kBoardModeCount) return DecodeResult::kBadValue;
  const bool v2 = f.dlc == info(out.kKind).dlc;
  if (v2 && (f.data[4] < 2 || f.data[7] > 1)) return DecodeResult::kBadValue;
  out.nmt_state = f.data[0];
  out.mode = static_cast<BoardMode>(f.data[1]);
  out.uptime_s = get_le16(&f.data[2]);
  out.protocol_version = v2 ? f.data[4] : 1;
  out.strategy = static_cast<StrategyId>(v2 ? f.data[5] : 0);
  out.monitors = v2 ? f.data[6] : 0;
  out.configuration = static_cast<ConfigurationState>(v2 ? f.data[7] : 0);
  return DecodeResult::kOk;
}

Status encode_any(const AnyMessage& m, std::uint8_t node_id, CanFrame& out) {
  switch (m.kind) {
    case MessageKind::kFtFault: return encode(m.fault, node_id, out);
    case MessageKind::kFtStop: return encode(m.stop, node_id, out);
    case MessageKind::kRobotCommand: return encode(m.command, node_id, out);
    case MessageKind::kFtMotion: return encode(m.motion, node_id, out);
    case MessageKind::kRobotMotionAck: return encode(m.ack, node_id, out);
    case MessageKind::kRobotPoseXy: return encode(m.pose_xy, node_id, out);
    case MessageKind::kRobotPoseZ: return encode(m.pose_z, node_id, out);
    case MessageKind::kRobotPoseRotation: return encode(m.pose_rotation, node_id, out);
    case MessageKind::kRobotToolOrientation: return encode(m.orientation, node_id, out);
    case MessageKind::kFtStatus: return encode(m.status, node_id, out);
    case MessageKind::kRobotHeartbeat: return encode(m.robot_heartbeat, node_id, out);
    case MessageKind::kFtProgress: return encode(m.progress, node_id, out);
    case MessageKind::kFtMonitor: return encode(m.monitor, node_id, out);
    case MessageKind::kFtIdentity: return encode(m.identity, node_id, out);
    case MessageKind::kFtWrenchForce: return encode(m.force, node_id, out);
    case MessageKind::kFtWrenchTorque: return encode(m.torque, node_id, out);
    case MessageKind::kFtTransfer: return encode(m.transfer, node_id, out);
    case MessageKind::kRobotTransfer: return encode(m.robot_transfer, node_id, out);
    case MessageKind::kFtHeartbeat: return encode(m.heartbeat, node_id, out);
  }
  return Status::kInvalidArgument;
}

DecodeResult decode_any(const CanFrame& f, std::uint8_t node_id, AnyMessage& out) {
  MessageKind k;
  if (!identify(f.id, node_id, k) || f.extended) return DecodeResult::kUnknownId;
  out.kind = k;
  switch (k) {
    case MessageKind::kFtFault: return decode(f, node_id, out.fault);
    case MessageKind::kFtStop: return decode(f, node_id, out.stop);
    case MessageKind::kRobotCommand: return decode(f, node_id, out.command);
    case MessageKind::kFtMotion: return decode(f, node_id, out.motion);
    case MessageKind::kRobotMotionAck: return decode(f, node_id, out.ack);
    case MessageKind::kRobotPoseXy: return decode(f, node_id, out.pose_xy);
    case MessageKind::kRobotPoseZ: return decode(f, node_id, out.pose_z);
    case MessageKind::kRobotPoseRotation: return decode(f, node_id, out.pose_rotation);
    case MessageKind::kRobotToolOrientation: return decode(f, node_id, out.orientation);
    case MessageKind::kFtStatus: return decode(f, node_id, out.status);
    case MessageKind::kRobotHeartbeat: return decode(f, node_id, out.robot_heartbeat);
    case MessageKind::kFtProgress: return decode(f, node_id, out.progress);
    case MessageKind::kFtMonitor: return decode(f, node_id, out.monitor);
    case MessageKind::kFtIdentity: return decode(f, node_id, out.identity);
    case MessageKind::kFtWrenchForce: return decode(f, node_id, out.force);
    case MessageKind::kFtWrenchTorque: return decode(f, node_id, out.torque);
    case MessageKind::kFtTransfer: return decode(f, node_id, out.transfer);
    case MessageKind::kRobotTransfer: return decode(f, node_id, out.robot_transfer);
    case MessageKind::kFtHeartbeat: return decode(f, node_id, out.heartbeat);
  }
  return DecodeResult::kUnknownId;
}

}  // namespace ftskill::proto
