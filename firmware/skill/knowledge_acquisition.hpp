// firmware/skill/knowledge_acquisition.hpp — the ACQ-PKB knowledge-base acquisition routine (seed
// 000 §4.2.2) as a sequence of commands: for each of the twelve primitives p in the seed's order,
// offset / descend / record / retreat / return.
//
//   offset   to where p is the correction: a motion opposite to p by offset_um (Rz+/Rz-: by
//            offset_mdeg). Z+ has no offset (straight down at the centre until the parts press
//            along Z); Z- has no offset and no descent (its pattern is the free-space one).
//   descend  Z- steps of descent_step_um until the settled F reaches record_merit_milli or a
//            percept since the last motion reached guard_merit_milli; none after max_descent_steps:
//            kNoContact.
//   record   the measurement is recorded (the controller lets the rules name the motion and stores
//            the pair).
//   retreat  Z+ by the distance descended (none when nothing was descended).
//   return   the offset undone (p itself by the offset), then the next primitive.
// After the twelfth: kFinished.
//
// The routine does not measure, move or store: it names the next command, and the controller
// carries it out (a measurement without motion, or a motion whose acknowledgement starts the next
// measurement). Use: start(), then begin() for the first command, then on_measurement() once per
// settled measurement. expired() bounds the whole routine by timeout_us.
// Cost: every function O(1); the object is 48 bytes on the board.
#pragma once

#include <cstdint>

#include "core/motion.hpp"
#include "platform/status.hpp"
#include "skill/action.hpp"
#include "skill/settings.hpp"

namespace ftskill::skill {

struct AcquisitionCommand {
  enum class Kind : std::uint8_t {
    kMeasure = 0,    // take a measurement where the peg is, without moving
    kMotion = 1,     // make this motion, then measure
    kFinished = 2,   // all twelve primitives visited
    kNoContact = 3,  // the descent found no contact within max_descent_steps: abort
  };
  Kind kind = Kind::kMeasure;
  MotionPrimitive primitive = MotionPrimitive::kNone;  // kMotion
  std::int32_t amount = 0;                             // kMotion: um or mdeg
  MotionPurpose purpose = MotionPurpose::kAcquisitionOffset;  // kMotion
};

// What one measurement decided.
struct AcquisitionDecision {
  bool record = false;   // record this measurement as the pair of `recorded`
  MotionPrimitive recorded = MotionPrimitive::kNone;
  bool returned = false; // the peg is back at the start, out of contact, for the next primitive
  AcquisitionCommand next;
};

class KnowledgeAcquisition {
 public:
  // kInvalidArgument (nothing changes) for settings outside their ranges (settings.hpp); else the
  // routine starts at X+ at now_us and kOk.
  [[nodiscard]] Status start(const KnowledgeAcquisitionSettings& a, std::uint64_t now_us);
  // The first command of the current primitive (kFinished past the twelfth).
  AcquisitionCommand begin();
  // One settled measurement with F = merit_milli; guard_hit: a percept since the last motion
  // reached guard_merit_milli.
  AcquisitionDecision on_measurement(std::uint32_t merit_milli, bool guard_hit);

  // More than timeout_us since start().
  bool expired(std::uint64_t now_us) const { return now_us - started_us_ > settings_.timeout_us; }
  // The primitive being acquired, 0..12 (12: finished).
  std::uint8_t index() const { return index_; }
  std::uint32_t guard_merit_milli() const { return settings_.guard_merit_milli; }

 private:
  enum class Step : std::uint8_t { kFreeSpace, kOffset, kDescend, kRetreat, kReturn };

  AcquisitionCommand descend_or_record(std::uint32_t merit_milli, bool guard_hit, AcquisitionDecision& d);
  AcquisitionCommand retreat_or_return(AcquisitionDecision& d);
  AcquisitionCommand next_primitive(AcquisitionDecision& d);
  AcquisitionCommand motion(MotionPrimitive p, std::int32_t amount, MotionPurpose purpose) const;

  KnowledgeAcquisitionSettings settings_;
  Step step_ = Step::kOffset;
  std::uint8_t index_ = 0;
  std::uint16_t descent_steps_ = 0;
  bool offset_made_ = false;
  std::uint64_t started_us_ = 0;
};

}  // namespace ftskill::skill
