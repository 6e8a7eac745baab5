// drivers/can_sim/can_sim.hpp — the in-process CAN bus of the simulation.
//
// A SimCanNetwork connects up to kMaxEndpoints endpoints (board, simulated robot controller,
// capture listener, SLCAN bridge ...). A frame sent by one endpoint is delivered, in send order,
// to every other endpoint's receive queue, stamped with the network clock: deterministic, no
// threads, no wire delay. Each endpoint is a CanBus.
//
// Faults to inject: set_bus_off(true) on an endpoint makes its send() return kBusOff (counted as a
// bus-off event on the transition) until set_bus_off(false); set_tx_blocked(true) makes send()
// return kQueueFull. A full receive queue (kRxCapacity) drops the new frame and counts an overrun.
// Cost: send() O(endpoints); receive() O(1). No allocation (about 2 KiB per endpoint).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/ring.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"

namespace ftskill::can_sim {

class SimCanNetwork;

class SimCanEndpoint final : public CanBus {
 public:
  static constexpr std::size_t kRxCapacity = 64;

  CanSendResult send(const CanFrame& frame) override;
  bool receive(CanRxFrame& out) override;
  CanCounters counters() const override { return counters_; }
  bool bus_off() const override { return bus_off_; }

  void set_bus_off(bool off);
  void set_tx_blocked(bool blocked) { tx_blocked_ = blocked; }
  std::size_t pending() const { return rx_.size(); }

 private:
  friend class SimCanNetwork;
  void deliver(const CanFrame& frame, std::uint64_t timestamp_us);

  SimCanNetwork* network_ = nullptr;
  Ring<CanRxFrame, kRxCapacity> rx_;
  bool bus_off_ = false;
  bool tx_blocked_ = false;
  CanCounters counters_;
};

class SimCanNetwork {
 public:
  static constexpr std::size_t kMaxEndpoints = 6;

  explicit SimCanNetwork(const Clock& clock) : clock_(clock) {}
  SimCanNetwork(const SimCanNetwork&) = delete;
  SimCanNetwork& operator=(const SimCanNetwork&) = delete;

  // Endpoint i (0..kMaxEndpoints-1), connected on first use. Out-of-range i is a contract violation.
  SimCanEndpoint& endpoint(std::size_t i);
  std::uint64_t frames_carried() const { return frames_; }

 private:
  friend class SimCanEndpoint;
  void broadcast(const SimCanEndpoint& from, const CanFrame& frame);

  const Clock& clock_;
  SimCanEndpoint endpoints_[kMaxEndpoints];
  bool connected_[kMaxEndpoints] = {};
  std::uint64_t frames_ = 0;
};

}  // namespace ftskill::can_sim
