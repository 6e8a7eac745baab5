// firmware/proto/messages.hpp — every ftskill CAN frame: identifiers, field structs, encode, decode.
//
// This is the one place that knows each frame layout (docs/can-protocol.md is the prose,
// docs/ftskill.dbc the machine-readable copy; tests/firmware/proto/dbc_test.cpp checks all three
// agree). Both directions are here: the board encodes FT_* and decodes ROBOT_*, the simulated robot
// controller and the capture analyser do the opposite, with the same functions.
//
// Addressing: classic CAN 2.0A, 11-bit ids. id = base id of the message + node id, node id 1..15
// (default 1). Lower id wins arbitration: fault and stop first, telemetry last (table below).
//
//   message                 base   dlc  E2E  direction     content
//   FT_FAULT                0x080   8   no   board->robot  CANopen EMCY style: code, register, data
//   FT_STOP                 0x090   8   yes  board->robot  stop now: reason, fault code, last seq
//   ROBOT_COMMAND           0x0A0   8   yes  robot->board  acquire KB, insert, monitor, stop, ...
//   FT_MOTION               0x100   8   yes  board->robot  one corrective motion: primitive, step, seq
//   ROBOT_MOTION_ACK        0x110   4   no   robot->board  sequence number, done or failed
//   ROBOT_POSE_XY           0x150   8   yes  robot->board  tool point x, y in the base frame (µm)
//   ROBOT_POSE_Z            0x160   8   yes  robot->board  tool point z (µm)
//   ROBOT_POSE_ROTATION     0x170   8   yes  robot->board  tool orientation roll, pitch, yaw (0.01°)
//   ROBOT_TOOL_ORIENTATION  0x180   8   no   robot->board  gravity direction in the tool frame (Q14)
//   FT_STATUS               0x190   8   no   board->robot  mode, zone, progress, KB counts, fault bits
//   ROBOT_HEARTBEAT         0x1A0   2   no   robot->board  robot state, alive counter (supervised)
//   FT_PROGRESS             0x1B0   8   no   board->robot  insertion counts: motions, alignment, learned, Z-
//   FT_MONITOR              0x1C0   8   no   board->robot  a monitor's report: unit, label, distance, flags
//   FT_IDENTITY             0x1E0   8   no   board->robot  firmware, commit, configuration, images (4 rows)
//   FT_WRENCH_FORCE         0x280   8   no   board->robot  Fx Fy Fz, 0.01 N, sample number
//   FT_WRENCH_TORQUE        0x290   8   no   board->robot  Mx My Mz, 0.001 N·m, sample number
//   FT_TRANSFER             0x580   8   no   board->robot  image transfer, the board's side (multiplexed)
//   ROBOT_TRANSFER          0x600   8   no   robot->board  image transfer, the robot's side (multiplexed)
//   FT_HEARTBEAT            0x700   8   no   board->robot  NMT state, mode, uptime; v2: version, strategy,
//                                                         monitors, configuration (4 bytes: version 1)
//
// E2E (AUTOSAR profile 1 style, see e2e.hpp): byte 0 is the CRC-8 (poly 0x1D, init 0, no final
// XOR) over the Data ID low byte, the Data ID high byte and bytes 1..7; the counter (0..14) is the
// low nibble of byte 1. The Data ID is the frame's own 11-bit identifier, so a frame from another
// node or of another message never passes the check. All multi-byte fields are little-endian
// (DBC byte order Intel, @1).
//
// Invalid inputs: encode() returns kInvalidArgument (and leaves `out` unchanged) for a node id
// outside 1..15, a counter above 14 or an enumerated field outside its documented codes. decode()
// reports why a frame was refused (DecodeResult); `out` is unspecified unless the result is kOk.
// Cost: every function is O(8) with no allocation; E2E frames add one CRC over 9 bytes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "core/zone.hpp"
#include "platform/can_frame.hpp"
#include "platform/status.hpp"
#include "platform/wrench.hpp"

namespace ftskill::proto {

constexpr std::uint8_t kMinNodeId = 1;
constexpr std::uint8_t kMaxNodeId = 15;
constexpr std::uint8_t kDefaultNodeId = 1;
constexpr std::uint8_t kMaxE2eCounter = 14;  // counters run 0..14 and wrap (profile 1)

enum class MessageKind : std::uint8_t {
  kFtFault,
  kFtStop,
  kRobotCommand,
  kFtMotion,
  kRobotMotionAck,
  kRobotPoseXy,
  kRobotPoseZ,
  kRobotPoseRotation,
  kRobotToolOrientation,
  kFtStatus,
  kRobotHeartbeat,
  kFtProgress,
  kFtMonitor,
  kFtIdentity,
  kFtWrenchForce,
  kFtWrenchTorque,
  kFtTransfer,
  kRobotTransfer,
  kFtHeartbeat,
};
constexpr std::size_t kMessageCount = 19;

enum class Direction : std::uint8_t { kBoardToRobot, kRobotToBoard };

struct MessageInfo {
  MessageKind kind;
  const char* name;  // exactly as in docs/ftskill.dbc
  std::uint16_t base_id;
  std::uint8_t dlc;
  bool e2e;
  Direction direction;
  std::uint8_t v1_dlc = 0;  // the version-1 length a reader also takes (FT_HEARTBEAT: 4); 0: none
};

// The protocol version this build speaks (docs/can-protocol.md, "Version 2"). FT_HEARTBEAT says it.
constexpr std::uint8_t kProtocolVersion = 2;

// In identifier (= priority) order.
constexpr MessageInfo kMessages[kMessageCount] = {
    {MessageKind::kFtFault, "FT_FAULT", 0x080, 8, false, Direction::kBoardToRobot},
    {MessageKind::kFtStop, "FT_STOP", 0x090, 8, true, Direction::kBoardToRobot},
    {MessageKind::kRobotCommand, "ROBOT_COMMAND", 0x0A0, 8, true, Direction::kRobotToBoard},
    {MessageKind::kFtMotion, "FT_MOTION", 0x100, 8, true, Direction::kBoardToRobot},
    {MessageKind::kRobotMotionAck, "ROBOT_MOTION_ACK", 0x110, 4, false, Direction::kRobotToBoard},
    {MessageKind::kRobotPoseXy, "ROBOT_POSE_XY", 0x150, 8, true, Direction::kRobotToBoard},
    {MessageKind::kRobotPoseZ, "ROBOT_POSE_Z", 0x160, 8, true, Direction::kRobotToBoard},
    {MessageKind::kRobotPoseRotation, "ROBOT_POSE_ROTATION", 0x170, 8, true, Direction::kRobotToBoard},
    {MessageKind::kRobotToolOrientation, "ROBOT_TOOL_ORIENTATION", 0x180, 8, false, Direction::kRobotToBoard},
    {MessageKind::kFtStatus, "FT_STATUS", 0x190, 8, false, Direction::kBoardToRobot},
    {MessageKind::kRobotHeartbeat, "ROBOT_HEARTBEAT", 0x1A0, 2, false, Direction::kRobotToBoard},
    {MessageKind::kFtProgress, "FT_PROGRESS", 0x1B0, 8, false, Direction::kBoardToRobot},
    {MessageKind::kFtMonitor, "FT_MONITOR", 0x1C0, 8, false, Direction::kBoardToRobot},
    {MessageKind::kFtIdentity, "FT_IDENTITY", 0x1E0, 8, false, Direction::kBoardToRobot},
    {MessageKind::kFtWrenchForce, "FT_WRENCH_FORCE", 0x280, 8, false, Direction::kBoardToRobot},
    {MessageKind::kFtWrenchTorque, "FT_WRENCH_TORQUE", 0x290, 8, false, Direction::kBoardToRobot},
    {MessageKind::kFtTransfer, "FT_TRANSFER", 0x580, 8, false, Direction::kBoardToRobot},
    {MessageKind::kRobotTransfer, "ROBOT_TRANSFER", 0x600, 8, false, Direction::kRobotToBoard},
    {MessageKind::kFtHeartbeat, "FT_HEARTBEAT", 0x700, 8, false, Direction::kBoardToRobot, 4},
};

constexpr const MessageInfo& info(MessageKind k) { return kMessages[static_cast<std::size_t>(k)]; }
constexpr bool valid_node_id(std::uint8_t node_id) { return node_id >= kMinNodeId && node_id <= kMaxNodeId; }
// The frame identifier of message k for a node (node_id must be valid).
constexpr std::uint32_t can_id(MessageKind k, std::uint8_t node_id) { return info(k).base_id + node_id; }
// Which message an identifier is for this node; false for anything else. O(kMessageCount).
bool identify(std::uint32_t id, std::uint8_t node_id, MessageKind& out);

// ---- Enumerated fields --------------------------------------------------------------------------

// FT_MOTION.Phase is the strategy's motion phase itself (core/motion.hpp): one type, its value on
// the wire.
using ::ftskill::MotionPhase;
using ::ftskill::kMotionPhaseCount;

enum class StopReason : std::uint8_t {
  kRobotCommand = 0,       // the robot sent ROBOT_COMMAND stop
  kInsertionComplete = 1,  // end condition reached
  kFault = 2,              // see fault_code
  kHeartbeatLost = 3,      // robot heartbeat timed out
  kAckTimeout = 4,         // a motion was not acknowledged after the retries
  kOverload = 5,           // force or torque over its limit
  kSensorFault = 6,
  kUnknownContactState = 7,  // the controller found no prediction
  // Version 2:
  kAcquisitionComplete = 8,  // the knowledge-base acquisition ended as asked
  kMonitor = 9,              // a monitor asked for the stop (FT_FAULT says why)
};
constexpr std::uint8_t kStopReasonCount = 10;

enum class RobotCommandCode : std::uint8_t {
  kAcquireKnowledgeBase = 1,
  kInsert = 2,
  kMonitor = 3,
  kStop = 4,
  kTare = 5,
  kClearKnowledgeBase = 6,
  kRepositionDone = 7,
  // Version 2:
  kSelectStrategy = 8,  // option: strategy id (StrategyId), argument: the strategy's options
  kMonitors = 9,        // option: bit mask of the monitors to run, argument: reaction flags
  kIdentify = 10,       // the board answers with its FT_IDENTITY rows
};
constexpr bool is_valid_command(std::uint8_t c) { return c >= 1 && c <= 10; }

// FT_HEARTBEAT.Strategy, ROBOT_COMMAND select strategy's option: the strategies of the plan
// (docs/can-protocol.md, "Codes added in version 2"). A board runs those it has.
enum class StrategyId : std::uint8_t {
  kNeuralNetwork = 0,     // seed 000
  kContactFormation = 1,  // seed 002
  kRigidImpedance = 2,    // seed 004's baselines and policy
  kFuzzyStiffness = 3,
  kStiffnessPolicy = 4,
};
constexpr std::uint8_t kStrategyIdCount = 5;

// FT_HEARTBEAT.Configuration.
// kConfigured: a stored configuration record, or one the composition root was given (the
// simulation's cell record); kDevelopmentDefaults: neither (FT_STATUS then sets its bit 13).
enum class ConfigurationState : std::uint8_t { kDevelopmentDefaults = 0, kConfigured = 1 };

enum class AckResult : std::uint8_t { kDone = 0, kFailed = 1 };

enum class BoardMode : std::uint8_t {
  kIdle = 0,
  kAcquiringKnowledgeBase = 1,
  kInserting = 2,
  kMonitoring = 3,
  kStopped = 4,
  kFault = 5,
  kTaring = 6,
};
constexpr std::uint8_t kBoardModeCount = 7;

// FT_STATUS.Zone is the controller's zone itself (core/zone.hpp): one type, its value on the wire.
using ::ftskill::Zone;
using ::ftskill::kZoneCount;

// FT_STATUS.FaultBits: latched conditions since the last clear (bit numbers).
enum FaultBit : std::uint16_t {
  kFaultBitArtmapFull = 1u << 0,
  kFaultBitHeartbeatLost = 1u << 1,
  kFaultBitAckTimeout = 1u << 2,
  kFaultBitBusOff = 1u << 3,
  kFaultBitOverload = 1u << 4,
  kFaultBitSensorFault = 1u << 5,
  kFaultBitKnowledgeBaseCorrupt = 1u << 6,
  kFaultBitTxDropped = 1u << 7,
  kFaultBitRxRejected = 1u << 8,
  kFaultBitContractViolation = 1u << 9,
  kFaultBitUnknownContactState = 1u << 10,
  kFaultBitMotionFailed = 1u << 11,
  // Version 2:
  kFaultBitMonitorUnknownState = 1u << 12,
  kFaultBitConfigurationDefault = 1u << 13,  // no stored configuration: the development defaults
  kFaultBitImageRefused = 1u << 14,
  kFaultBitFlashWear = 1u << 15,             // an erase counter past its warning level
};

// FT_FAULT.FaultCode: ftskill's own code; emcy_code() maps it to the CANopen EMCY class.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kHeartbeatLost = 1,
  kAckTimeout = 2,
  kMotionFailed = 3,  // the robot acknowledged a motion with "failed"
  kBusOff = 4,        // sent after recovery: data = number of bus-off events
  kForceOverload = 5,
  kTorqueOverload = 6,
  kSensorFault = 7,
  kArtmapFull = 8,
  kKnowledgeBaseCorrupt = 9,
  kContractViolation = 10,
  kTxOverflow = 11,
  kUnknownContactState = 12,  // the controller found no prediction
  // Version 2: the causes version 1 had to share a code with another.
  kMeritLimit = 13,           // the merit figure (seed 000 Eq. 2) at or over F_limit
  kMotionRefused = 14,        // the link refused a motion the strategy asked for
  kNoContact = 15,            // an acquisition descent met nothing
  kAcquisitionTimeout = 16,
  kMotionBudget = 17,         // an insertion used up its motions
  kMonitorUnknownState = 18,  // a monitor does not know the contact state
  kMonitorTimingAlarm = 19,   // a monitor saw the process out of its time window
};
constexpr std::uint8_t kFaultCodeCount = 20;

// CANopen error register bits (CiA 301 object 0x1001) used by FT_FAULT.
constexpr std::uint8_t kErrorRegisterGeneric = 1u << 0;
constexpr std::uint8_t kErrorRegisterCommunication = 1u << 4;
constexpr std::uint8_t kErrorRegisterManufacturer = 1u << 7;

struct EmcyClass {
  std::uint16_t emcy_code;
  std::uint8_t error_register;
};
// CiA 301 classes: 0x8130 heartbeat, 0x8140 recovered from bus off, 0x8110 CAN overrun (objects
// lost), 0x8100 communication, 0x5000 device hardware, 0x6100 internal software, 0x6300 data set,
// 0xFF00 device specific; 0x0000 for kNone (error reset).
constexpr EmcyClass emcy_class(FaultCode c) {
  switch (c) {
    case FaultCode::kNone: return {0x0000, 0};
    case FaultCode::kHeartbeatLost: return {0x8130, kErrorRegisterGeneric | kErrorRegisterCommunication};
    case FaultCode::kAckTimeout: return {0x8100, kErrorRegisterGeneric | kErrorRegisterCommunication};
    case FaultCode::kMotionFailed: return {0xFF00, kErrorRegisterGeneric | kErrorRegisterManufacturer};
    case FaultCode::kBusOff: return {0x8140, kErrorRegisterGeneric | kErrorRegisterCommunication};
    case FaultCode::kForceOverload: return {0xFF00, kErrorRegisterGeneric | kErrorRegisterManufacturer};
    case FaultCode::kTorqueOverload: return {0xFF00, kErrorRegisterGeneric | kErrorRegisterManufacturer};
    case FaultCode::kSensorFault: return {0x5000, kErrorRegisterGeneric};
    case FaultCode::kArtmapFull: return {0x6100, kErrorRegisterGeneric | kErrorRegisterManufacturer};
    case FaultCode::kKnowledgeBaseCorrupt: return {0x6300, kErrorRegisterGeneric};
    case FaultCode::kContractViolation: return {0x6100, kErrorRegisterGeneric};
    case FaultCode::kTxOverflow: return {0x8110, kErrorRegisterGeneric | kErrorRegisterCommunication};
    case FaultCode::kUnknownContactState:
    case FaultCode::kMeritLimit:
    case FaultCode::kNoContact:
    case FaultCode::kAcquisitionTimeout:
    case FaultCode::kMotionBudget:
    case FaultCode::kMonitorUnknownState:
    case FaultCode::kMonitorTimingAlarm: return {0xFF00, kErrorRegisterGeneric | kErrorRegisterManufacturer};
    case FaultCode::kMotionRefused: return {0x8110, kErrorRegisterGeneric | kErrorRegisterCommunication};
  }
  return {0xFF00, kErrorRegisterGeneric};
}
// The names of the codes as the DBC's value tables (docs/ftskill.dbc, VAL_) spell them: the one
// spelling of each code in consoles, JSON and reports ("heartbeat lost", ...; JSON keys replace the
// spaces by '_'); "invalid" outside the codes. The DBC test checks every one against the DBC.
const char* to_string(FaultCode c);
const char* to_string(StopReason r);
const char* to_string(RobotCommandCode c);
const char* to_string(BoardMode m);
// Zone and MotionPhase are core types; their names (the DBC's) are core's to_string.
using ::ftskill::to_string;
const char* to_string(AckResult r);
const char* to_string(StrategyId s);
const char* to_string(ConfigurationState c);

// ---- Image transfers (docs/can-protocol.md, "Images over CAN (v2)") ----------------------------
//
// FT_TRANSFER and ROBOT_TRANSFER are multiplexed by byte 0: a command, or 0x80 | sequence for a
// data segment of seven bytes (bytes 1-7; sequence = segment number mod 128). The DBC lists each
// command as a multiplexed group (Command M, mN); data segments are in its comment, because DBC
// multiplexing names single values, not the range 0x80..0xFF. The image kind is a plain number
// (persist's kind ids, firmware/persist/record_store.hpp): the codec carries any value, and the
// transfer engine (firmware/transfer) refuses a kind the board does not take, with a reason.

constexpr std::size_t kSegmentBytes = 7;        // image bytes a data segment carries
constexpr std::uint8_t kSegmentFlag = 0x80;     // byte 0 of a data segment: 0x80 | sequence
constexpr std::uint8_t kSequenceMask = 0x7F;    // sequence = segment number mod 128

enum class RobotTransferCommand : std::uint8_t {
  kBeginWrite = 0x01,  // kind, layout, length
  kEndWrite = 0x02,    // kind, CRC-32 of the image
  kAbort = 0x03,       // kind
  kBeginRead = 0x04,   // kind
  kList = 0x05,        // -
  kWhereAmI = 0x06,    // kind, offset: in a read, the robot's acknowledgement (next offset it expects)
  kData = 0x80,        // a segment: sequence, 7 bytes
};

enum class FtTransferCommand : std::uint8_t {
  kBeginAccepted = 0x41,    // kind, layout (read: the image's), length (write: largest; read: the image's)
  kAcknowledgement = 0x42,  // kind, the next offset the board expects
  kCommitted = 0x43,        // kind, CRC-32 (write: committed; read: every byte acknowledged)
  kRefused = 0x44,          // kind, reason, detail
  kListEntry = 0x45,        // kind, layout, length (kind 0 ends the list: length = images listed)
  kListEntryCrc = 0x46,     // kind, CRC-32
  kData = 0x80,             // a segment of a read: sequence, 7 bytes
};

// FT_TRANSFER refused: why (1..9), with a detail word (docs/can-protocol.md lists what it holds).
enum class TransferRefusal : std::uint8_t {
  kUnknownKind = 1,
  kLayoutVersion = 2,
  kSize = 3,
  kCrc = 4,
  kConfigurationMismatch = 5,  // the image does not match the board's configuration
  kBusy = 6,                   // a strategy moves the robot
  kStoreFull = 7,
  kOutOfSequence = 8,
  kNotAuthenticated = 9,
};
constexpr std::uint8_t kTransferRefusalCount = 9;  // codes 1..9
constexpr bool is_valid_refusal(std::uint8_t r) { return r >= 1 && r <= kTransferRefusalCount; }
// Segment number -> the sequence in byte 0 (mod 128).
constexpr std::uint8_t segment_sequence(std::uint32_t segment) { return static_cast<std::uint8_t>(segment & kSequenceMask); }
// The DBC's names (VAL_), as the other codes' to_string; every data segment (0x80..0xFF) is "data".
const char* to_string(RobotTransferCommand c);
const char* to_string(FtTransferCommand c);
const char* to_string(TransferRefusal r);

// CANopen NMT states carried in FT_HEARTBEAT.NmtState.
constexpr std::uint8_t kNmtStopped = 0x04;
constexpr std::uint8_t kNmtOperational = 0x05;
constexpr std::uint8_t kNmtPreOperational = 0x7F;

// ---- Field structs (plain aggregates; value-initialise with {}) ---------------------------------

struct FtFault {
  static constexpr MessageKind kKind = MessageKind::kFtFault;
  std::uint16_t emcy_code;
  std::uint8_t error_register;
  FaultCode fault_code;
  std::uint32_t fault_data;
};
// A fault frame with the EMCY class of its code filled in.
constexpr FtFault make_fault(FaultCode code, std::uint32_t data) {
  const EmcyClass e = emcy_class(code);
  return FtFault{e.emcy_code, e.error_register, code, data};
}

struct FtStop {
  static constexpr MessageKind kKind = MessageKind::kFtStop;
  std::uint8_t counter;  // 0..14
  StopReason reason;
  FaultCode fault_code;
  std::uint16_t last_sequence;  // sequence number of the last FT_MOTION sent (0 if none)
};

struct RobotCommand {
  static constexpr MessageKind kKind = MessageKind::kRobotCommand;
  std::uint8_t counter;  // 0..14
  RobotCommandCode command;
  std::uint8_t option;  // insert: 0 detect chamfer at first contact, 1 chamfered, 2 chamferless; else 0
  std::uint32_t argument;  // insert: target depth in micrometres (0 = configured); else 0
};

struct FtMotion {
  static constexpr MessageKind kKind = MessageKind::kFtMotion;
  std::uint8_t counter;  // 0..14
  MotionPrimitive primitive;  // 0..11 (never kNone)
  MotionPhase phase;
  std::uint16_t step;      // micrometres for translations, millidegrees for Rz+ / Rz-
  std::uint16_t sequence;  // increments per new motion; a retry repeats it
};

struct RobotMotionAck {
  static constexpr MessageKind kKind = MessageKind::kRobotMotionAck;
  std::uint16_t sequence;
  AckResult result;
};

struct RobotToolOrientation {
  static constexpr MessageKind kKind = MessageKind::kRobotToolOrientation;
  // Unit gravity direction in the tool frame, Q14 (16384 = 1.0). decode() refuses vectors whose
  // length is outside 0.9..1.1.
  std::int16_t gx, gy, gz;
};
constexpr float kGravityQ14 = 16384.0f;

struct FtStatus {
  static constexpr MessageKind kKind = MessageKind::kFtStatus;
  BoardMode mode;
  Zone zone;
  std::uint8_t progress_half_percent;  // insertion progress, 0..200 = 0..100 %
  std::uint8_t pkb_count;              // primitive knowledge base entries
  std::uint16_t ekb_count;             // ARTMAP categories (experience knowledge base)
  std::uint16_t fault_bits;            // FaultBit
};

// Counts of the current insertion (of the last one once it ended; all 0 before the first), sent
// with every FT_STATUS. motions = alignment_motions + z_minus_motions; decode() refuses a frame
// where it does not hold (a corrupted or foreign frame), encode() refuses such a message. The
// counts restart at 0 with each insertion and saturate at 65535.
struct FtProgress {
  static constexpr MessageKind kKind = MessageKind::kFtProgress;
  std::uint16_t motions;            // corrective and Z- motions sent in this insertion
  std::uint16_t alignment_motions;  // of them, alignment (everything but Z-)
  std::uint16_t patterns_learned;   // pattern-motion pairs learned on line in this insertion
  std::uint16_t z_minus_motions;    // of them, Z- (the end condition counts these)
};

struct RobotHeartbeat {
  static constexpr MessageKind kKind = MessageKind::kRobotHeartbeat;
  std::uint8_t robot_state;  // 0 idle, 1 ready, 2 moving, 3 fault; others refused
  std::uint8_t alive;        // increments per heartbeat, wraps at 255 (informative)
};

struct FtWrenchForce {
  static constexpr MessageKind kKind = MessageKind::kFtWrenchForce;
  std::int16_t fx, fy, fz;  // 0.01 N
  std::uint16_t sample;     // the same number in the matching FT_WRENCH_TORQUE
};
struct FtWrenchTorque {
  static constexpr MessageKind kKind = MessageKind::kFtWrenchTorque;
  std::int16_t mx, my, mz;  // 0.001 N·m
  std::uint16_t sample;
};
constexpr float kForceLsbNewton = 0.01f;
constexpr float kTorqueLsbNewtonMetre = 0.001f;
// Telemetry from SI values, rounded to nearest and saturated at the int16 range (±327.67 N,
// ±32.767 N·m); NaN becomes 0.
FtWrenchForce make_force(const Wrench& w, std::uint16_t sample);
FtWrenchTorque make_torque(const Wrench& w, std::uint16_t sample);

// The robot's side of a transfer. Only the fields of `command` are carried (encode() writes zeros
// for the others; decode() leaves them 0): begin write kind, layout, length; end write kind, crc;
// abort and begin read kind; where am I kind, offset; data sequence, data.
struct RobotTransfer {
  static constexpr MessageKind kKind = MessageKind::kRobotTransfer;
  RobotTransferCommand command;
  std::uint8_t sequence;   // data: segment number mod 128 (0..127)
  std::uint8_t kind;       // image kind
  std::uint16_t layout;    // begin write: the image's layout version
  std::uint32_t length;    // begin write: the image's length in bytes
  std::uint32_t crc;       // end write: CRC-32 (ISO-HDLC) of the image
  std::uint32_t offset;    // where am I: in a read, the next offset the robot expects; 0 in a write
  std::uint8_t data[kSegmentBytes];  // data: image bytes (past the image's end: 0)
};

// The board's side of a transfer, likewise: begin accepted kind, layout, length; acknowledgement
// kind, offset; committed kind, crc; refused kind, reason, detail; list entry kind, layout,
// length; list entry CRC kind, crc; data sequence, data.
struct FtTransfer {
  static constexpr MessageKind kKind = MessageKind::kFtTransfer;
  FtTransferCommand command;
  std::uint8_t sequence;
  std::uint8_t kind;
  TransferRefusal reason;
  std::uint16_t layout;
  std::uint32_t length;
  std::uint32_t offset;
  std::uint32_t crc;
  std::uint32_t detail;
  std::uint8_t data[kSegmentBytes];  // 32 bytes in all (an answer queued by firmware/transfer)
};

// The robot's pose (docs/can-protocol.md, "ROBOT_POSE"): the tool centre point in the robot's base
// frame, in three E2E frames that carry the same 4-bit sample number (byte 1, bits 4-7, beside the
// counter). Positions are signed 24-bit micrometres (±8.388607 m; encode() refuses more), angles
// signed 16-bit hundredths of a degree, Z-Y-X Euler angles (yaw about base Z, then pitch, then roll).
constexpr std::int32_t kPoseMaxMicrometres = 8388607;
constexpr std::uint8_t kPoseSampleCount = 16;  // sample numbers run 0..15 and wrap
struct RobotPoseXy {
  static constexpr MessageKind kKind = MessageKind::kRobotPoseXy;
  std::uint8_t counter;  // 0..14
  std::uint8_t sample;   // 0..15
  std::int32_t x_um, y_um;
};
struct RobotPoseZ {
  static constexpr MessageKind kKind = MessageKind::kRobotPoseZ;
  std::uint8_t counter;
  std::uint8_t sample;
  std::int32_t z_um;  // bytes 5-7 are 0; decode() refuses a frame where they are not
};
struct RobotPoseRotation {
  static constexpr MessageKind kKind = MessageKind::kRobotPoseRotation;
  std::uint8_t counter;
  std::uint8_t sample;
  std::int16_t roll_cdeg, pitch_cdeg, yaw_cdeg;  // 0.01°
};

// FT_MONITOR: one report of a monitor (docs/can-protocol.md, "FT_MONITOR"). The contact-state map
// (monitor 0) reports the winning unit's column and row, its label (kMonitorNoLabel: unlabelled),
// the distance to it in 1/4096 of a full scale (saturated at 65535) and the flags; `sequence`
// counts its reports (wraps at 255).
constexpr std::uint8_t kMonitorNoLabel = 0xFF;
constexpr std::uint8_t kMonitorFlagUnknownSample = 0x01;  // this sample is farther than mu from every unit
constexpr std::uint8_t kMonitorFlagUnknownState = 0x02;   // unknown for the configured run of samples
constexpr std::uint8_t kMonitorFlagTimingAlarm = 0x04;    // a region out of its time window, or one skipped
constexpr std::uint8_t kMonitorFlagInContact = 0x08;      // the force says contact (only then unknown counts)
constexpr std::uint8_t kMonitorFlagStopAsked = 0x10;      // the monitor asked for a stop on this sample
constexpr std::uint8_t kMonitorFlagMask = 0x1F;
struct FtMonitor {
  static constexpr MessageKind kKind = MessageKind::kFtMonitor;
  std::uint8_t monitor;  // 0 contact-state map (the monitor bit of FT_HEARTBEAT)
  std::uint8_t flags;    // kMonitorFlag*; other bits refused
  std::uint8_t unit_x, unit_y;
  std::uint8_t label;
  std::uint16_t distance;  // 1/4096 full scale
  std::uint8_t sequence;
};

// FT_IDENTITY: what the board carries, in four rows (byte 0) the board sends in order after
// ROBOT_COMMAND identify. Only the row's fields are carried (encode() writes zeros for the rest;
// decode() leaves them 0). Its images are then listed by the transfer's list (FT_TRANSFER).
constexpr std::uint8_t kIdentityRows = 4;
constexpr std::size_t kCommitBytes = 7;  // the commit's first 14 hex digits
// Row 2's configuration flags.
constexpr std::uint8_t kConfigurationFlagConfigured = 0x01;  // a configuration, not the development defaults
constexpr std::uint8_t kConfigurationFlagPending = 0x02;     // a newer stored record takes effect at the next reset
struct FtIdentity {
  static constexpr MessageKind kKind = MessageKind::kFtIdentity;
  std::uint8_t row;  // 0..3
  // Row 0: the firmware's version, the protocol version, the node id, the active strategy and the
  // monitors that run (bit mask).
  std::uint8_t firmware_major, firmware_minor, firmware_patch;
  std::uint8_t protocol_version;
  std::uint8_t node_id;
  StrategyId strategy;
  std::uint8_t monitors;
  // Row 1: the commit the firmware was built from (7 bytes, 14 hex digits; zeros when unknown).
  std::uint8_t commit[kCommitBytes];
  // Row 2: configuration flags (kConfigurationFlag*), the configuration record's format version
  // and the CRC-32 of the configuration the board runs (0 for the development defaults).
  std::uint8_t configuration_flags;
  std::uint16_t configuration_layout;
  std::uint32_t configuration_crc;
  // Row 3: the images the store holds, and the most any of its flash sectors was erased.
  std::uint8_t image_count;
  std::uint32_t max_sector_erases;
};

// Version 2 sends 8 bytes; a 4-byte frame is version 1 and decodes with protocol_version 1 and the
// version-2 fields 0. encode() writes the version-1 form when protocol_version is 1 (for tools that
// write version-1 captures), the version-2 form otherwise.
struct FtHeartbeat {
  static constexpr MessageKind kKind = MessageKind::kFtHeartbeat;
  std::uint8_t nmt_state;  // kNmtOperational, ...
  BoardMode mode;
  std::uint16_t uptime_s;  // wraps after 18.2 h
  std::uint8_t protocol_version = kProtocolVersion;
  StrategyId strategy = StrategyId::kNeuralNetwork;  // the active strategy
  std::uint8_t monitors = 0;                         // bit mask of the monitors that run
  ConfigurationState configuration = ConfigurationState::kDevelopmentDefaults;
};

// ---- Encode / decode ----------------------------------------------------------------------------

enum class DecodeResult : std::uint8_t {
  kOk,
  kUnknownId,    // not one of our identifiers for this node (or node id invalid)
  kWrongFormat,  // extended id or remote frame
  kWrongLength,  // dlc differs from the message's fixed length
  kBadCrc,       // E2E CRC mismatch
  kBadValue,     // a field outside its codes (counter 15, primitive 12, unknown command, ...)
};
const char* to_string(DecodeResult r);

Status encode(const FtFault& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtStop& m, std::uint8_t node_id, CanFrame& out);
Status encode(const RobotCommand& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtMotion& m, std::uint8_t node_id, CanFrame& out);
Status encode(const RobotMotionAck& m, std::uint8_t node_id, CanFrame& out);
Status encode(const RobotPoseXy& m, std::uint8_t node_id, CanFrame& out);        // + a position out of range
Status encode(const RobotPoseZ& m, std::uint8_t node_id, CanFrame& out);
Status encode(const RobotPoseRotation& m, std::uint8_t node_id, CanFrame& out);
Status encode(const RobotToolOrientation& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtStatus& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtProgress& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtIdentity& m, std::uint8_t node_id, CanFrame& out);  // + a row above 3
Status encode(const FtMonitor& m, std::uint8_t node_id, CanFrame& out);   // + a flag bit not defined
Status encode(const RobotHeartbeat& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtWrenchForce& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtWrenchTorque& m, std::uint8_t node_id, CanFrame& out);
Status encode(const FtTransfer& m, std::uint8_t node_id, CanFrame& out);     // + a sequence above 127
Status encode(const RobotTransfer& m, std::uint8_t node_id, CanFrame& out);  // + a sequence above 127
Status encode(const FtHeartbeat& m, std::uint8_t node_id, CanFrame& out);

// Each checks id, format, length, CRC (E2E messages) and value ranges, in that order.
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtFault& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtStop& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotCommand& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtMotion& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotMotionAck& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotPoseXy& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotPoseZ& out);  // kBadValue: bytes 5-7 not 0
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotPoseRotation& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotToolOrientation& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtStatus& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtProgress& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtIdentity& out);  // kBadValue: a row above 3
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtMonitor& out);   // kBadValue: an undefined flag
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotHeartbeat& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtWrenchForce& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtWrenchTorque& out);
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtTransfer& out);     // kBadValue: unknown command, reason
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, RobotTransfer& out);  // kBadValue: unknown command
DecodeResult decode(const CanFrame& f, std::uint8_t node_id, FtHeartbeat& out);

// Any frame of either direction: identifies it, then decodes into the member of that kind (the
// other members keep their values). For the capture analyser, the dissector tests and the fuzzer.
struct AnyMessage {
  MessageKind kind;
  FtFault fault;
  FtStop stop;
  RobotCommand command;
  FtMotion motion;
  RobotMotionAck ack;
  RobotPoseXy pose_xy;
  RobotPoseZ pose_z;
  RobotPoseRotation pose_rotation;
  RobotToolOrientation orientation;
  FtStatus status;
  RobotHeartbeat robot_heartbeat;
  FtProgress progress;
  FtMonitor monitor;
  FtIdentity identity;
  FtWrenchForce force;
  FtWrenchTorque torque;
  FtTransfer transfer;
  RobotTransfer robot_transfer;
  FtHeartbeat heartbeat;
};
DecodeResult decode_any(const CanFrame& f, std::uint8_t node_id, AnyMessage& out);
// The member of m.kind encoded as for node_id (the other members are ignored); what that
// message's encode returns. The inverse of decode_any: a frame that decodes re-encodes to itself.
Status encode_any(const AnyMessage& m, std::uint8_t node_id, CanFrame& out);

// The node id a frame's identifier belongs to, if it is one of ours for some node 1..15.
bool identify_any_node(std::uint32_t id, MessageKind& kind, std::uint8_t& node_id);

}  // namespace ftskill::proto
