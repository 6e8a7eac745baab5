// firmware/core/zone.hpp — the zone of seed 000 Fig. 2 that the last evaluated correction fell in:
// the neural network controller decides it (firmware/skill, Pattern-Motion Selection) and FT_STATUS
// carries it (firmware/proto, the same codes on the wire). One type for both: the wire code is the
// enum's value. Its names are the DBC's (to_string below; proto uses it).
#pragma once

#include <cstdint>

namespace ftskill {

enum class Zone : std::uint8_t {
  kNone = 0,           // nothing evaluated yet (free space, or a new insertion)
  kLearning = 1,       // F_after < ratio x F_before: the pair is learned (Eq. 1)
  kRecall = 2,         // otherwise, below F_limit: recall only
  kErrorRecovery = 3,  // F >= F_limit: stop, fault, wait for a reposition
};
constexpr std::uint8_t kZoneCount = 4;

// The DBC's names ("error recovery"); "invalid" outside the enum. O(1).
constexpr const char* to_string(Zone z) {
  switch (z) {
    case Zone::kNone: return "none";
    case Zone::kLearning: return "learning";
    case Zone::kRecall: return "recall";
    case Zone::kErrorRecovery: return "error recovery";
  }
  return "invalid";
}

}  // namespace ftskill
