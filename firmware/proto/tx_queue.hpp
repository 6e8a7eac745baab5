// firmware/proto/tx_queue.hpp — bounded transmit queue with four priority classes.
//
// Classes, served strictly in this order: kSafety (FT_FAULT, FT_STOP) > kMotion (FT_MOTION) >
// kStatus (FT_STATUS, FT_PROGRESS, FT_HEARTBEAT) > kTelemetry (FT_WRENCH_*). Each class is a FIFO
// ring of compile-time capacity; push() on a full class refuses the frame (Status::kFull), counts
// the drop for that class and never overwrites a queued frame. Within a class the order is FIFO.
// Cost: push/front/pop O(1), purge O(capacity); no allocation. Not thread-safe (one caller).
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/can_frame.hpp"
#include "platform/status.hpp"

namespace ftskill::proto {

enum class TxClass : std::uint8_t { kSafety = 0, kMotion = 1, kStatus = 2, kTelemetry = 3 };
constexpr std::size_t kTxClassCount = 4;

template <std::size_t Capacity>
class FrameRing {
  static_assert(Capacity >= 1, "a ring holds at least one frame");

 public:
  [[nodiscard]] Status push(const CanFrame& f) {
    if (size_ == Capacity) return Status::kFull;
    frames_[(head_ + size_) % Capacity] = f;
    ++size_;
    return Status::kOk;
  }
  const CanFrame& front() const { return frames_[head_]; }  // only when !empty()
  void pop() {
    if (size_ == 0) return;
    head_ = (head_ + 1) % Capacity;
    --size_;
  }
  void clear() { head_ = size_ = 0; }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  CanFrame frames_[Capacity] = {};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

// Capacities: safety 8, motion 2 (one motion plus its retry), status 4, telemetry 8.
class PriorityTxQueue {
 public:
  static constexpr std::size_t kSafetyCapacity = 8;
  static constexpr std::size_t kMotionCapacity = 2;
  static constexpr std::size_t kStatusCapacity = 4;
  static constexpr std::size_t kTelemetryCapacity = 8;

  [[nodiscard]] Status push(TxClass c, const CanFrame& f) {
    const Status s = push_raw(c, f);
    if (s != Status::kOk) ++dropped_[static_cast<std::size_t>(c)];
    return s;
  }
  // Free slots in a class (to push two frames atomically).
  std::size_t free_slots(TxClass c) const {
    switch (c) {
      case TxClass::kSafety: return safety_.capacity() - safety_.size();
      case TxClass::kMotion: return motion_.capacity() - motion_.size();
      case TxClass::kStatus: return status_.capacity() - status_.size();
      case TxClass::kTelemetry: return telemetry_.capacity() - telemetry_.size();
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
    return false;
  }
  void pop(TxClass c) {
    switch (c) {
      case TxClass::kSafety: safety_.pop(); break;
      case TxClass::kMotion: motion_.pop(); break;
      case TxClass::kStatus: status_.pop(); break;
      case TxClass::kTelemetry: telemetry_.pop(); break;
    }
  }
  void purge(TxClass c) {
    switch (c) {
      case TxClass::kSafety: safety_.clear(); break;
      case TxClass::kMotion: motion_.clear(); break;
      case TxClass::kStatus: status_.clear(); break;
      case TxClass::kTelemetry: telemetry_.clear(); break;
    }
  }
  std::size_t size() const { return safety_.size() + motion_.size() + status_.size() + telemetry_.size(); }
  std::uint32_t dropped(TxClass c) const { return dropped_[static_cast<std::size_t>(c)]; }

 private:
  Status push_raw(TxClass c, const CanFrame& f) {
    switch (c) {
      case TxClass::kSafety: return safety_.push(f);
      case TxClass::kMotion: return motion_.push(f);
      case TxClass::kStatus: return status_.push(f);
      case TxClass::kTelemetry: return telemetry_.push(f);
    }
    return Status::kInvalidArgument;
  }

  FrameRing<kSafetyCapacity> safety_;
  FrameRing<kMotionCapacity> motion_;
  FrameRing<kStatusCapacity> status_;
  FrameRing<kTelemetryCapacity> telemetry_;
  std::uint32_t dropped_[kTxClassCount] = {};
};

}  // namespace ftskill::proto
