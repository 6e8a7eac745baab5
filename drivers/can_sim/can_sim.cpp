#include "can_sim/can_sim.hpp"

#include "core/contract.hpp"

namespace ftskill::can_sim {

CanSendResult SimCanEndpoint::send(const CanFrame& frame) {
  CanSendResult r = CanSendResult::kSent;
  if (!frame.valid() || network_ == nullptr) {
    r = CanSendResult::kError;
  } else if (bus_off_) {
    r = CanSendResult::kBusOff;
  } else if (tx_blocked_) {
    r = CanSendResult::kQueueFull;
  }
  if (r != CanSendResult::kSent) {
    ++counters_.tx_dropped;
    return r;
  }
  ++counters_.tx_frames;
  network_->broadcast(*this, frame);
  return r;
}

bool SimCanEndpoint::receive(CanRxFrame& out) {
  if (!rx_.pop(out)) return false;
  ++counters_.rx_frames;
  return true;
}

void SimCanEndpoint::set_bus_off(bool off) {
  if (off && !bus_off_) ++counters_.bus_off_events;
  bus_off_ = off;
}

void SimCanEndpoint::deliver(const CanFrame& frame, std::uint64_t timestamp_us) {
  if (bus_off_) return;  // a bus-off controller does not take part in the bus
  if (!rx_.push(CanRxFrame{frame, timestamp_us})) ++counters_.rx_overruns;
}

SimCanEndpoint& SimCanNetwork::endpoint(std::size_t i) {
  FTSKILL_EXPECT(i < kMaxEndpoints);
  if (!connected_[i]) {
    connected_[i] = true;
    endpoints_[i].network_ = this;
  }
  return endpoints_[i];
}

void SimCanNetwork::broadcast(const SimCanEndpoint& from, const CanFrame& frame) {
  ++frames_;
  const std::uint64_t t = clock_.now_us();
  for (std::size_t i = 0; i < kMaxEndpoints; ++i) {
    if (connected_[i] && &endpoints_[i] != &from) endpoints_[i].deliver(frame, t);
  }
}

}  // namespace ftskill::can_sim
