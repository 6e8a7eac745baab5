// firmware/secf/event_trigger.hpp — the event trigger of seed 002's hybrid model (§III:
// p(kδ+δ) = r(y(kδ)), at most one event per control period δ), with the transient filter of §IV-A
// applied on line.
//
// RULES
//   - An SECF becomes an event only after it has been classified for persist_us without a break
//     (default 100 ms: §IV-A drops classes faster than 10 Hz, a human's reflex bandwidth).
//   - An unclassified sample keeps the previous sample's SECF (§IV-A: "we assume that the SECF has
//     not changed"): it neither breaks nor starts a persistence run.
//   - One call is one control period and gives at most one event.
//   - force(): a force guard (§III: the guard triggers the classifier and the supervisor) makes the
//     SECF that is persisting but not yet an event one at once; nothing when it already is the
//     current SECF.
// COST: O(1), a few comparisons; 24 bytes. No heap.
#pragma once

#include <cstdint>

#include "secf/contact_formation.hpp"

namespace ftskill::secf {

struct TriggerEvent {
  bool fired = false;
  std::uint8_t secf = kUnclassified;
  std::uint64_t time_us = 0;
  bool by_guard = false;  // made by force(), before its persistence time
};

class EventTrigger {
 public:
  explicit EventTrigger(std::uint32_t persist_us = 100000) : persist_us_(persist_us) {}

  void set_persistence(std::uint32_t persist_us) { persist_us_ = persist_us; }
  std::uint32_t persistence() const { return persist_us_; }

  // Forget everything: no current SECF, no run. O(1).
  void reset();
  // One control period's classification (an SECF or kUnclassified) at time now_us (monotonic).
  TriggerEvent update(std::uint64_t now_us, std::uint8_t classified);
  // The force guard fired in this period (call after update(), only when it gave no event).
  TriggerEvent force(std::uint64_t now_us);

  std::uint8_t current() const { return current_; }      // the SECF of the last event
  std::uint8_t candidate() const { return candidate_; }  // the SECF persisting now

 private:
  std::uint32_t persist_us_;
  std::uint8_t current_ = kUnclassified;
  std::uint8_t candidate_ = kUnclassified;
  std::uint64_t since_us_ = 0;
};

}  // namespace ftskill::secf
