// tests/doubles/can_bus_spy.hpp — a CanBus that records every frame sent and delivers frames the
// test queues for receive(). send() returns next_send_result (kSent by default) and only records
// the frame when that is kSent.
#pragma once

#include <deque>
#include <vector>

#include "platform/can_bus.hpp"

namespace ftskill::test {

class CanBusSpy final : public CanBus {
 public:
  CanSendResult send(const CanFrame& frame) override {
    if (!frame.valid()) {
      ++counters_.tx_dropped;
      return CanSendResult::kError;
    }
    if (next_send_result != CanSendResult::kSent) {
      ++counters_.tx_dropped;
      return next_send_result;
    }
    sent.push_back(frame);
    ++counters_.tx_frames;
    return CanSendResult::kSent;
  }

  bool receive(CanRxFrame& out) override {
    if (inbox.empty()) return false;
    out = inbox.front();
    inbox.pop_front();
    ++counters_.rx_frames;
    return true;
  }

  CanCounters counters() const override { return counters_; }
  bool bus_off() const override { return bus_off_state; }

  void inject(const CanFrame& frame, std::uint64_t timestamp_us) { inbox.push_back(CanRxFrame{frame, timestamp_us}); }

  std::vector<CanFrame> sent;
  std::deque<CanRxFrame> inbox;
  CanSendResult next_send_result = CanSendResult::kSent;
  bool bus_off_state = false;

 private:
  CanCounters counters_;
};

}  // namespace ftskill::test
