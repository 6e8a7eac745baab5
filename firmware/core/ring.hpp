// firmware/core/ring.hpp — a bounded first-in first-out queue of N values of T, stored in place.
//
// The one ring buffer of ftskill (frame queues, the controller's outbox, receive rings). Capacity
// is a compile-time constant (N >= 1); nothing is allocated. T must be default-constructible and
// copy-assignable.
//
// Contract: push() on a full ring returns false and changes nothing (the caller decides what a full
// queue means: count it, refuse, or treat it as a contract violation); pop() on an empty ring
// returns false and leaves `out` untouched (discard_front() likewise returns false); front() and at() on a missing element are contract
// violations (FTSKILL_EXPECT). Cost: every operation is O(1); the object is N x sizeof(T) plus two
// indices. Not thread-safe: one caller, or the caller's own critical section (an interrupt that
// pushes while the main loop pops needs one).
#pragma once

#include <cstddef>

#include "core/contract.hpp"

namespace ftskill {

template <typename T, std::size_t N>
class Ring {
  static_assert(N >= 1, "a ring holds at least one value");

 public:
  static constexpr std::size_t kCapacity = N;

  [[nodiscard]] bool push(const T& value) {
    if (count_ == N) return false;
    items_[(head_ + count_) % N] = value;
    ++count_;
    return true;
  }

  [[nodiscard]] bool pop(T& out) {
    if (count_ == 0) return false;
    out = items_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }

  // Removes the oldest value without reading it; false (nothing changes) when empty.
  bool discard_front() {
    if (count_ == 0) return false;
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }

  // The oldest value (the next pop()).
  const T& front() const {
    FTSKILL_EXPECT(count_ > 0);
    return items_[head_];
  }

  // The i-th oldest value, 0 = front().
  const T& at(std::size_t i) const {
    FTSKILL_EXPECT(i < count_);
    return items_[(head_ + i) % N];
  }

  void clear() {
    head_ = 0;
    count_ = 0;
  }

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == N; }

 private:
  T items_[N] = {};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace ftskill
