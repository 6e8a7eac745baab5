// platform/can_bus.hpp — a CAN controller or CAN transport (bxCAN, SocketCAN, SLCAN, in-process).
//
// Thread model: one caller (the cooperative scheduler). Implementations may fill their receive
// queue from an interrupt; receive() is then the only consumer.
#pragma once

#include <cstdint>

#include "platform/can_frame.hpp"

namespace ftskill {

// Outcome of CanBus::send. Tri-state plus bus-off, as ArduPilot's AP_HAL CAN does.
enum class [[nodiscard]] CanSendResult : std::uint8_t {
  kSent,       // accepted by the controller or transport for transmission
  kQueueFull,  // no transmit slot free now; nothing was queued; try again later
  kBusOff,     // controller is bus-off; nothing was queued
  kError,      // invalid frame or transport failure; nothing was queued
};

struct CanCounters {
  std::uint32_t tx_frames = 0;      // frames accepted by send()
  std::uint32_t tx_dropped = 0;     // send() calls that returned anything but kSent
  std::uint32_t rx_frames = 0;      // frames delivered by receive()
  std::uint32_t rx_overruns = 0;    // frames lost because the receive queue was full
  std::uint32_t rx_malformed = 0;   // frames or lines the transport could not decode
  std::uint32_t bus_errors = 0;     // error frames / error interrupts seen
  std::uint32_t bus_off_events = 0; // transitions into bus-off
};

class CanBus {
 public:
  // Queue one frame for transmission. Never blocks. O(1).
  virtual CanSendResult send(const CanFrame& frame) = 0;
  // Take the oldest received frame, if any. Never blocks. Returns false when nothing is waiting.
  virtual bool receive(CanRxFrame& out) = 0;
  virtual CanCounters counters() const = 0;
  virtual bool bus_off() const = 0;

 protected:
  ~CanBus() = default;  // not deletable through the interface: no heap, no deleting destructor
};

}  // namespace ftskill
