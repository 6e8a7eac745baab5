// firmware/skill/action.hpp — what the controller asks of the board: the Action and its vocabulary
// (behaviour modes, fault codes, motion purposes).
//
// The application turns each Action into a CAN frame (FT_MOTION, FT_STOP, FT_FAULT) or a
// bookkeeping step (a save after learning); see controller.hpp for the order and the bounds.
#pragma once

#include <cstdint>

#include "core/fault.hpp"
#include "core/motion.hpp"

namespace ftskill::skill {

enum class Mode : std::uint8_t {
  kIdle = 0,
  kInsertion = 1,
  kAcquisition = 2,
  kDone = 3,           // end condition reached (insertion) or twelve primitives visited (acquisition)
  kErrorRecovery = 4,  // F >= F_limit: stopped, waiting for reposition_done()
  kFault = 5,          // latched fault: stopped, waiting for clear_fault()
};


// Lower-case names for consoles and JSON ("error-recovery"); "unknown" for a value outside the enum.
// O(1). (The fault causes are core/fault.hpp's Fault, the board's one fault vocabulary.)
const char* to_string(Mode m);

enum class MotionPurpose : std::uint8_t {
  kInsertion = 0,          // Z- step (free space, or predicted Z-)
  kAlignment = 1,          // recalled correction in contact
  kAcquisitionOffset = 2,
  kAcquisitionDescent = 3,
  kAcquisitionRetreat = 4, // back up by the distance descended
  kAcquisitionReturn = 5,  // undo the offset
};

enum class ActionKind : std::uint8_t {
  kMotion = 0,      // send FT_MOTION(primitive, amount); the link gives it its sequence number
  kStop = 1,        // send FT_STOP; no motion follows until recovered
  kFault = 2,       // send FT_FAULT(code)
  kLearned = 3,     // a pair was learned (network and EKB changed): schedule a save
  kFinished = 4,    // insertion end condition reached / acquisition complete
};

struct Action {
  ActionKind kind = ActionKind::kMotion;
  MotionPrimitive primitive = MotionPrimitive::kNone;
  std::int32_t amount = 0;         // kMotion: um (translations, per axis) or mdeg (Rz)
  MotionPurpose purpose = MotionPurpose::kInsertion;
  Fault fault = Fault::kNone;  // kFault, kStop: the cause
  Mode mode = Mode::kIdle;         // kFinished: which behaviour finished
};

}  // namespace ftskill::skill
