// firmware/secf/event_trigger.cpp — persistence filter and event trigger; rules in the header.
#include "secf/event_trigger.hpp"

namespace ftskill::secf {

void EventTrigger::reset() {
  current_ = kUnclassified;
  candidate_ = kUnclassified;
  since_us_ = 0;
}

TriggerEvent EventTrigger::update(std::uint64_t now_us, std::uint8_t classified) {
  TriggerEvent e;
  if (classified == kUnclassified) classified = candidate_;  // keeps the previous SECF
  if (classified == kUnclassified) return e;                 // nothing classified yet
  if (classified != candidate_) {
    candidate_ = classified;
    since_us_ = now_us;
  }
  if (candidate_ != current_ && now_us - since_us_ >= persist_us_) {
    current_ = candidate_;
    e.fired = true;
    e.secf = current_;
    e.time_us = now_us;
  }
  return e;
}

TriggerEvent EventTrigger::force(std::uint64_t now_us) {
  TriggerEvent e;
  if (candidate_ == kUnclassified || candidate_ == current_) return e;
  current_ = candidate_;
  e.fired = true;
  e.secf = current_;
  e.time_us = now_us;
  e.by_guard = true;
  return e;
}

}  // namespace ftskill::secf
