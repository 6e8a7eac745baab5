// firmware/core/fault.cpp — see fault.hpp.
#include "core/fault.hpp"

namespace ftskill {

const char* to_string(Fault f) {
  constexpr const char* kNames[kFaultCount] = {
      "none",           "force-limit",     "torque-limit", "merit-limit",         "sensor-fault",
      "heartbeat-lost", "motion-timeout",  "motion-rejected", "no-contact",       "acquisition-timeout",
      "no-prediction",  "motion-budget",   "link-fault",   "contract",            "monitor-unknown-state"};
  const auto i = static_cast<std::uint8_t>(f);
  return i < kFaultCount ? kNames[i] : "unknown";
}

}  // namespace ftskill
