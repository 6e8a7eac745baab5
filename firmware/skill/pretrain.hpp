// firmware/skill/pretrain.hpp — pre-training the network on a knowledge base (GVN-PKB or ACQ-PKB).
#pragma once

#include <cstdint>

#include "platform/status.hpp"
#include "skill/seams.hpp"

namespace ftskill::skill {

struct PretrainReport {
  std::uint32_t learned = 0;  // pairs the network learned (every epoch counted)
  std::uint32_t skipped = 0;  // pairs whose motion is kNone or no primitive (every epoch counted)
};

// Every pair of base, in order, once per epoch (seed 000 §3.2.1: epochs = 2). Pairs whose motion is
// not a primitive are skipped and counted. Returns the network's status (kFull, ...) and stops when
// it refuses a pair; kOk otherwise (also for epochs 0 or an empty base). report is added to, not
// cleared. Cost: O(epochs x pairs x Network::learn).
[[nodiscard]] Status pretrain(Network& network, KnowledgeSource& base, std::uint8_t epochs, PretrainReport& report);

}  // namespace ftskill::skill
