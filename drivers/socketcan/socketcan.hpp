// drivers/socketcan/socketcan.hpp — Linux SocketCAN (raw CAN socket) as a CanBus. HOST_ONLY.
//
// Opening: socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW), bound to the interface, with every
// error class subscribed (CAN_RAW_ERR_FILTER = CAN_ERR_MASK) and kernel receive timestamps
// (SO_TIMESTAMP). The constructor throws SocketCanError whose message says what failed and what
// to do; on a kernel without AF_CAN (as on the build machines of this project: EAFNOSUPPORT) it
// says so and names the alternatives (`--can slcan:DEVICE`, `--can sim`, `modprobe can_raw`).
//
// send(): one write() of a struct can_frame; EAGAIN/ENOBUFS (the interface queue is full) ->
// kQueueFull, ENETDOWN -> kBusOff (interface down or the controller is bus-off), anything else ->
// kError. receive(): recvmsg() until a data frame arrives or the socket is empty; error frames are
// consumed and counted (bus_errors; CAN_ERR_BUSOFF sets bus_off() and counts a bus-off event,
// CAN_ERR_RESTARTED clears it). timestamp_us is the kernel's receive time (CLOCK_REALTIME, µs).
// Never blocks. Thread model: one caller.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "platform/can_bus.hpp"

namespace ftskill::socketcan {

class SocketCanError : public std::runtime_error {
 public:
  SocketCanError(const std::string& message, int error_number) : std::runtime_error(message), errno_(error_number) {}
  int error_number() const { return errno_; }

 private:
  int errno_;
};

// The message for a socket(PF_CAN) failure with errno e (exposed for the test of the no-AF_CAN path).
std::string explain_socket_failure(int e);

// True when this kernel can create a raw CAN socket at all.
bool kernel_has_af_can();

class SocketCanBus final : public CanBus {
 public:
  explicit SocketCanBus(const std::string& interface);
  ~SocketCanBus();
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  CanSendResult send(const CanFrame& frame) override;
  bool receive(CanRxFrame& out) override;
  CanCounters counters() const override { return counters_; }
  bool bus_off() const override { return bus_off_; }
  int fd() const { return fd_; }  // for poll()/select() in the host loop
  const std::string& interface() const { return interface_; }

 private:
  std::string interface_;
  int fd_ = -1;
  bool bus_off_ = false;
  CanCounters counters_;
};

}  // namespace ftskill::socketcan
