// firmware/proto/tx_queue.hpp — bounded transmit queue with four priority classes.
//
// Classes, served strictly in this order: kSafety (FT_FAULT, FT_STOP) > kMotion (FT_MOTION) >
// kStatus (FT_STATUS, FT_PROGRESS, FT_HEARTBEAT) > kTelemetry (FT_WRENCH_*) > kService
// (FT_TRANSFER, FT_IDENTITY: a transfer never delays the telemetry). Each class is a FIFO
// ring of compile-time capacity; push() on a full class refuses the frame (Status::kFull), counts
// the drop for that class and never overwrites a queued frame. Within a class the order is FIFO.
// Cost: push/front/pop O(1), purge O(capacity); no allocation. Not thread-safe (one caller).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/ring.hpp"
#include "platform/can_frame.hpp"
#include "platform/status.hpp"

namespace ftskill::proto {

enum class TxClass : std::uint8_t { kSafety = 0, kMotion = 1, kStatus = 2, kTelemetry = 3, kService = 4 };
constexpr std::size_t kTxClassCount = 5;

// Capacities: safety 8, motion 2 (one motion plus its retry), status 4, telemetry 8, service 8.
class PriorityTxQueue {
 public:
  static constexpr std::size_t kSafetyCapacity = 8;
  static constexpr std::size_t kMotionCapacity = 2;
  static constexpr std::size_t kStatusCapacity = 4;
  static constexpr std::size_t kTelemetryCapacity = 8;
  static constexpr std::size_t kServiceCapacity = 8;

  [[nodiscard]] Status push(TxClass c, const CanFrame& f) {
    const Status s = push_raw(c, f);
    if (s != Status::kOk) ++dropped_[static_cast<std::size_t>(c)];
    return s;
  }
  // Free slots in a class (to push two frames atomically).
  std::size_t free_slots(TxClass c) const {
    switch (c) {
      case TxClass::kSafety: return safety_.kCapacity - safety_.size();
      case TxClass::kMotion: return motion_.kCapacity - motion_.size();
      case TxClass::kStatus: return status_.kCapacity - status_.size();
      case TxClass::kTelemetry: return telemetry_.kCapacity - telemetry_.size();
      case TxClass::kService: return service_.kCapacity - service_.size();
    }
    return 0;
  }
  void count_drop(TxClass c) { ++dropped_[static_cast<std::size_t>(c)]; }

  // The most urgent queued frame; false when all classes are empty.
  bool front(CanFrame& out, TxClass& cls) const {
    if (!safety_.empty()) { out = safety_.front(); cls = TxClass::kSafety; return true; }
    if (!motion_.empty()) { out = motion_.front(); cls = TxClass::kMotion; return true; }
    if (!status_.empty()) { out = status_.front(); cls = TxClass::kStatus; return true; }
    if (!telemetry_.empty()) { out = telemetry_.front(); cls = TxClass::kTelemetry; return true; }
    if (!service_.empty()) { out = service_.front(); cls = TxClass::kService; return true; }
    return false;
  }
  void pop(TxClass c) {
    switch (c) {
      case TxClass::kSafety: (void)safety_.discard_front(); break;
      case TxClass::kMotion: (void)motion_.discard_front(); break;
      case TxClass::kStatus: (void)status_.discard_front(); break;
      case TxClass::kTelemetry: (void)telemetry_.discard_front(); break;
      case TxClass::kService: (void)service_.discard_front(); break;
    }
  }
  void purge(TxClass c) {
    switch (c) {
      case TxClass::kSafety: safety_.clear(); break;
      case TxClass::kMotion: motion_.clear(); break;
      case TxClass::kStatus: status_.clear(); break;
      case TxClass::kTelemetry: telemetry_.clear(); break;
      case TxClass::kService: service_.clear(); break;
    }
  }
  std::size_t size() const {
    return safety_.size() + motion_.size() + status_.size() + telemetry_.size() + service_.size();
  }
  std::uint32_t dropped(TxClass c) const { return dropped_[static_cast<std::size_t>(c)]; }

 private:
  Status push_raw(TxClass c, const CanFrame& f) {
    switch (c) {
      case TxClass::kSafety: return safety_.push(f) ? Status::kOk : Status::kFull;
      case TxClass::kMotion: return motion_.push(f) ? Status::kOk : Status::kFull;
      case TxClass::kStatus: return status_.push(f) ? Status::kOk : Status::kFull;
      case TxClass::kTelemetry: return telemetry_.push(f) ? Status::kOk : Status::kFull;
      case TxClass::kService: return service_.push(f) ? Status::kOk : Status::kFull;
    }
    return Status::kInvalidArgument;
  }

  Ring<CanFrame, kSafetyCapacity> safety_;
  Ring<CanFrame, kMotionCapacity> motion_;
  Ring<CanFrame, kStatusCapacity> status_;
  Ring<CanFrame, kTelemetryCapacity> telemetry_;
  Ring<CanFrame, kServiceCapacity> service_;
  std::uint32_t dropped_[kTxClassCount] = {};
};

}  // namespace ftskill::proto
