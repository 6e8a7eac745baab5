// ports/linux/canio/canio.hpp — the host program's one way to pick and open a CAN bus.
//
//   --can socketcan:IFACE     Linux SocketCAN (drivers/socketcan); fails with a message naming the
//                             alternatives where the kernel has no AF_CAN
//   --can slcan:DEVICE        a Lawicel SLCAN adapter on a serial device or pty (drivers/slcan);
//                             the channel is opened at the bit rate given to open_can()
//   --can sim                 the in-process bus (drivers/can_sim); the simulation attaches its
//                             robot controller (and anything else) to network() endpoints 1..5
//
// Usage from a subcommand:
//   canio::CanSpec spec = canio::parse_can_spec(option_text);        // throws CommandError(usage)
//   auto can = canio::open_can(spec, clock, 500000);                  // throws CommandError(I/O)
//   can->bus()      -> CanBus& for BoardLink (endpoint 0 for sim)
//   can->service()  -> call once per loop pass (SLCAN reads the serial line)
//   can->network()  -> SimCanNetwork* for sim, nullptr otherwise
// With --capture FILE: auto cap = canio::open_capture(FILE); canio::CapturingCanBus tap(can->bus(),
// *cap, clock, epoch_us); and hand `tap` to the BoardLink instead of can->bus().
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "can_sim/can_sim.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"

namespace ftskill::canio {

struct CanSpec {
  enum class Kind { kSocketCan, kSlcan, kSim };
  Kind kind = Kind::kSim;
  std::string target;  // interface or device; empty for sim
  std::string text;    // as given, for messages
};

// Throws host::CommandError(kExitUsage) naming --can and the accepted forms.
CanSpec parse_can_spec(const std::string& text);

class OpenCan {
 public:
  virtual ~OpenCan() = default;
  virtual CanBus& bus() = 0;
  virtual void service() {}
  virtual can_sim::SimCanNetwork* network() { return nullptr; }
  // "socketcan:can0", "slcan:/dev/ttyACM0 @ 500000 bit/s", "sim": for logs and capture names.
  virtual std::string describe() const = 0;
  // Interface name for candump captures: the SocketCAN interface, "slcan0" or "sim0".
  virtual std::string capture_interface() const = 0;
};

// Throws host::CommandError(kExitIoError) with the transport's message when it cannot be opened,
// kExitUsage for a bit rate SLCAN cannot set.
std::unique_ptr<OpenCan> open_can(const CanSpec& spec, const Clock& clock, std::uint32_t bitrate);

}  // namespace ftskill::canio
