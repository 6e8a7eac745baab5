// firmware/skill/outbox.hpp — the controller's outbox: a bounded FIFO of Actions.
//
// The controller pushes the actions one call decides (at most three: a stop, a fault and a
// finished, or a learned and a motion); the application drains them after every call. A push into
// a full outbox is a contract violation (FTSKILL_EXPECT), never a silent loss: with a drain after
// every call the outbox never holds more than three.
// Cost: push and take are O(1); the object is kCapacity Actions and two indices (a core Ring).
#pragma once

#include <cstddef>

#include "core/contract.hpp"
#include "core/ring.hpp"
#include "skill/action.hpp"

namespace ftskill::skill {

class Outbox {
 public:
  static constexpr std::size_t kCapacity = 8;

  // Appends a. Contract: size() < kCapacity.
  void push(const Action& a) {
    const bool queued = actions_.push(a);
    FTSKILL_EXPECT(queued);
  }

  // The oldest action into out and true; false (out untouched) when empty.
  [[nodiscard]] bool take(Action& out) { return actions_.pop(out); }

  std::size_t size() const { return actions_.size(); }
  bool empty() const { return actions_.empty(); }

 private:
  Ring<Action, kCapacity> actions_;  // core/ring.hpp, the one bounded FIFO
};

}  // namespace ftskill::skill
