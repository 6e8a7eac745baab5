// firmware/proto/fault_wire.cpp — see fault_wire.hpp (the table and its losses are drawn there).
#include "proto/fault_wire.hpp"

namespace ftskill::proto {
namespace {

using R = StopReason;
using C = FaultCode;

// In Fault order (index = the cause's code).
constexpr FaultOnTheWire kTable[kFaultCount] = {
    {R::kRobotCommand, C::kNone, 0},                                            // none
    {R::kOverload, C::kForceOverload, kFaultBitOverload},                      // force-limit
    {R::kOverload, C::kTorqueOverload, kFaultBitOverload},                     // torque-limit
    {R::kOverload, C::kMeritLimit, kFaultBitOverload},                         // merit-limit
    {R::kSensorFault, C::kSensorFault, kFaultBitSensorFault},                  // sensor-fault
    {R::kHeartbeatLost, C::kHeartbeatLost, 0},                                 // heartbeat-lost
    {R::kAckTimeout, C::kAckTimeout, 0},                                       // motion-timeout
    {R::kFault, C::kMotionFailed, kFaultBitMotionFailed},                      // motion-rejected
    {R::kUnknownContactState, C::kNoContact, kFaultBitUnknownContactState},    // no-contact
    {R::kFault, C::kAcquisitionTimeout, 0},                                    // acquisition-timeout
    {R::kUnknownContactState, C::kUnknownContactState, kFaultBitUnknownContactState},  // no-prediction
    {R::kFault, C::kMotionBudget, 0},                                          // motion-budget
    {R::kFault, C::kMotionRefused, 0},                                         // link-fault
    {R::kFault, C::kContractViolation, 0},                                     // contract
    {R::kMonitor, C::kMonitorUnknownState, kFaultBitMonitorUnknownState},     // monitor-unknown-state
};

}  // namespace

const FaultOnTheWire& on_the_wire(Fault f) {
  const auto i = static_cast<std::uint8_t>(f);
  return i < kFaultCount ? kTable[i] : kTable[static_cast<std::uint8_t>(Fault::kContract)];
}

}  // namespace ftskill::proto
