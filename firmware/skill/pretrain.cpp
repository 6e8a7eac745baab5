#include "skill/pretrain.hpp"

namespace ftskill::skill {

Status pretrain(Network& network, KnowledgeSource& base, std::uint8_t epochs, PretrainReport& report) {
  for (std::uint8_t e = 0; e < epochs; ++e) {
    NormalisedWrench p;
    MotionPrimitive m = MotionPrimitive::kNone;
    for (std::size_t i = 0; base.pair(i, p, m); ++i) {
      if (!is_valid_primitive(static_cast<std::uint8_t>(m))) {
        ++report.skipped;
        continue;
      }
      const Status s = network.learn(p, m);
      if (!ok(s)) return s;
      ++report.learned;
    }
  }
  return Status::kOk;
}

}  // namespace ftskill::skill
