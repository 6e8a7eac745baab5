// firmware/skill/outbox.hpp — the controller's outbox: a bounded FIFO of Actions.
//
// The controller pushes the actions one call decides (at most three: a stop, a fault and a
// finished, or a learned and a motion); the application drains them after every call. A push into
// a full outbox is a contract violation (FTSKILL_EXPECT), never a silent loss: with a drain after
// every call the outbox never holds more than three.
// Cost: push and take are O(1); the object is kCapacity Actions and two indices (136 bytes on the board).
#pragma once

#include <cstddef>

#include "core/contract.hpp"
#include "skill/action.hpp"

namespace ftskill::skill {

class Outbox {
 public:
  static constexpr std::size_t kCapacity = 8;

  // Appends a. Contract: size() < kCapacity.
  void push(const Action& a) {
    FTSKILL_EXPECT(count_ < kCapacity);
    slots_[(head_ + count_) % kCapacity] = a;
    ++count_;
  }

  // The oldest action into out and true; false (out untouched) when empty.
  [[nodiscard]] bool take(Action& out) {
    if (count_ == 0) return false;
    out = slots_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return true;
  }

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  Action slots_[kCapacity];
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace ftskill::skill
