// firmware/proto/fault_wire.hpp — the one table from the board's fault causes (core/fault.hpp) to
// the wire: the FT_STOP reason, the FT_FAULT code and the FT_STATUS fault bit of each cause.
//
//   cause                 FT_STOP reason          FT_FAULT code            FT_STATUS bit
//   none                  robot command           none                     -
//   force-limit           overload                force overload           overload
//   torque-limit          overload                torque overload          overload
//   merit-limit           overload                merit limit              overload
//   sensor-fault          sensor fault            sensor fault             sensor fault
//   heartbeat-lost        heartbeat lost          heartbeat lost           - (the link's own bit)
//   motion-timeout        ack timeout             ack timeout              - (the link's own bit)
//   motion-rejected       fault                   motion failed            motion failed
//   no-contact            unknown contact state   no contact               unknown contact state
//   acquisition-timeout   fault                   acquisition timeout      -
//   no-prediction         unknown contact state   unknown contact state    unknown contact state
//   motion-budget         fault                   motion budget            -
//   link-fault            fault                   motion refused           -
//   contract              fault                   contract violation       -
// Every cause has a fault code of its own (protocol version 2; version 1 shared five of them,
// docs/can-protocol.md, "Fault codes"). The board's own name of the cause is in its console report.
//
// Every stop reason and fault code here is a value of the DBC (proto::to_string), and every bit's
// DBC name is the name of its row's stop reason or fault code: the DBC test checks both. O(1).
#pragma once

#include <cstdint>

#include "core/fault.hpp"
#include "proto/messages.hpp"

namespace ftskill::proto {

struct FaultOnTheWire {
  StopReason stop;
  FaultCode code;
  std::uint16_t status_bit;  // one FaultBit, or 0: the cause sets no bit of its own
};

// The row of `f`; a value outside the enum gets the contract row (fault, contract violation).
const FaultOnTheWire& on_the_wire(Fault f);

}  // namespace ftskill::proto
