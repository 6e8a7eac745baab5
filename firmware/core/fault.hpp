// firmware/core/fault.hpp — the board's one fault vocabulary: every cause that stops motion or
// latches a fault, whoever finds it (the controller's safety screen, the F/T pipeline, the CAN link,
// a contract check). The wire has fewer codes: proto::on_the_wire() (firmware/proto/fault_wire.hpp)
// is the one table that maps each cause to its FT_STOP reason, FT_FAULT code and FT_STATUS fault
// bit, and docs/can-protocol.md lists where that mapping loses information.
//
// to_string() gives each cause's name for consoles and JSON ("force-limit"); "unknown" outside the
// enum. O(1).
#pragma once

#include <cstdint>

namespace ftskill {

enum class Fault : std::uint8_t {
  kNone = 0,
  kForceLimit = 1,          // |f| over its limit
  kTorqueLimit = 2,         // |m| over its limit
  kMeritLimit = 3,          // the merit figure (seed 000 Eq. 2) at or over F_limit
  kSensorFault = 4,         // the F/T pipeline flagged the sample or its configuration
  kHeartbeatLost = 5,       // the robot's heartbeat timed out
  kMotionTimeout = 6,       // a motion was not acknowledged in time
  kMotionRejected = 7,      // the robot acknowledged a motion with "failed"
  kNoContact = 8,           // an acquisition descent met nothing within its step limit
  kAcquisitionTimeout = 9,  // the acquisition routine ran out of time
  kNoPrediction = 10,       // neither the network nor the rules named a motion in contact
  kMotionBudget = 11,       // an insertion used up its motions
  kLinkFault = 12,          // CAN link: bus-off, or a motion the link could not queue
  kContract = 13,           // a contract violation reported by the port
  kMonitorUnknownState = 14,  // a monitor does not know the contact state (and its reaction is to stop)
};
constexpr std::uint8_t kFaultCount = 15;

const char* to_string(Fault f);

}  // namespace ftskill
