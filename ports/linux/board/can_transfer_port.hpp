// ports/linux/board/can_transfer_port.hpp — TransferClient's port over a CAN bus: ROBOT_TRANSFER
// out on 0x600 + node, FT_TRANSFER in from 0x580 + node (the codecs of firmware/proto/messages.hpp).
// Every other frame on the bus is counted and dropped; a FT_TRANSFER that does not decode is
// counted as malformed. wait() services the transport (SLCAN reads its serial line) and sleeps
// `idle_us` of real time.
#pragma once

#include <cstdint>
#include <functional>

#include "board/transfer_client.hpp"
#include "platform/can_bus.hpp"

namespace ftskill::board {

struct PortCounters {
  std::uint32_t sent = 0;
  std::uint32_t send_refused = 0;  // the bus refused a frame (queue full, bus off)
  std::uint32_t received = 0;      // FT_TRANSFER frames of this node, decoded
  std::uint32_t malformed = 0;     // FT_TRANSFER frames of this node that did not decode
  std::uint32_t other = 0;         // any other frame
};

class CanTransferPort final : public TransferPort {
 public:
  // node_id 1..15 (proto::valid_node_id); service runs the transport (may be empty).
  CanTransferPort(CanBus& bus, std::uint8_t node_id, std::function<void()> service = {},
                  std::uint32_t idle_us = 200);

  bool send(const proto::RobotTransfer& m) override;
  bool receive(proto::FtTransfer& out) override;
  void wait() override;

  const PortCounters& counters() const { return counters_; }

 private:
  CanBus& bus_;
  std::uint8_t node_id_;
  std::function<void()> service_;
  std::uint32_t idle_us_;
  PortCounters counters_{};
};

}  // namespace ftskill::board
