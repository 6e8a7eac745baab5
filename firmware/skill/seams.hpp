// firmware/skill/seams.hpp — what the controller needs from the rest of the board, as small
// interfaces in the style of platform/: pure virtual functions, a protected non-virtual destructor
// (nobody deletes through them). The composition (firmware/app) implements them on the Fuzzy
// ARTMAP, the fuzzy rules and the knowledge base, so the controller links against none of them;
// the tests implement them with fakes (tests/firmware/skill/fake_cell.hpp).
//
// Thread model: called only from inside the controller's calls (the application's control task),
// never concurrently. Each call is bounded by the implementation's cost (the ARTMAP's predict and
// learn are stated in firmware/artmap).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "platform/status.hpp"
#include "core/percept.hpp"

namespace ftskill::skill {

// The associative memory that recalls a correction for a pattern (Fuzzy ARTMAP on the board).
class Network {
 public:
  // The primitive recalled for p, or kNone when nothing resonates.
  virtual MotionPrimitive predict(const NormalisedWrench& p) = 0;
  // Learn the pair (p, m). kOk, kFull when the network is at capacity (nothing changed), or
  // kInvalidArgument for an m that is no primitive.
  [[nodiscard]] virtual Status learn(const NormalisedWrench& p, MotionPrimitive m) = 0;

 protected:
  ~Network() = default;
};

// The fuzzy rules (firmware/fuzzy on the board).
class RuleBook {
 public:
  // The primitive the chamfered or chamferless rule set names for p, or kNone.
  virtual MotionPrimitive classify(const NormalisedWrench& p, bool chamfered) = 0;
  // The chamfer decision at a first contact: true for the chamfered rules (also when inconclusive).
  virtual bool chamfered(const NormalisedWrench& p) = 0;

 protected:
  ~RuleBook() = default;
};

// Which way a pair entered the knowledge base.
enum class KnowledgeOrigin : std::uint8_t {
  kAcquired = 0,  // recorded by the ACQ-PKB acquisition routine
  kEnhanced = 1,  // learned on line (the Enhanced Knowledge Base grows from the primitive one)
};

// Where the controller stores the pairs it acquires or learns (the knowledge base on the board).
class KnowledgeSink {
 public:
  // Store (p, m). kOk, or kFull when the base is at capacity (nothing stored).
  [[nodiscard]] virtual Status store(const NormalisedWrench& p, MotionPrimitive m, KnowledgeOrigin origin) = 0;

 protected:
  ~KnowledgeSink() = default;
};

// A knowledge base read pair by pair, for pre-training (pretrain.hpp).
class KnowledgeSource {
 public:
  // Pair i into p and m and true; false when i is past the end (p and m untouched).
  virtual bool pair(std::size_t i, NormalisedWrench& p, MotionPrimitive& m) = 0;

 protected:
  ~KnowledgeSource() = default;
};

}  // namespace ftskill::skill
