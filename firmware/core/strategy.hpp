// firmware/core/strategy.hpp — the seam between the board and what it does with the wrench: a
// strategy decides the robot's motion from the filtered samples. The board runs one strategy at a
// time (today the neural network controller of seed 000 with its knowledge-base acquisition,
// firmware/nnc); monitors watch beside it (core/monitor.hpp).
//
// What a strategy sees (the application calls it from its control and safety tasks, never
// concurrently):
//   - every filtered sample, tared or faulted (on_percept), or the passing of a control period
//     without one (on_tick);
//   - the robot's commands addressed to it (on_command), the acknowledgement of its motion in
//     flight (on_motion_done), the robot's own state from its heartbeat (on_robot_state), the
//     robot's pose whenever one arrives (on_pose: a strategy that needs it decides what its
//     absence means; the others ignore it);
//   - faults found outside it (sensor, link, a monitor's stop; on_fault).
// What it asks for (take_request, drained by the application after every call): a motion
// primitive by an amount, a velocity reference, a stiffness with step increments, a stop, a fault
// report, a save of its knowledge, or "finished". It never touches the bus: the application hands
// each request to the link (proto::BoardLink), which alone decides what goes on the wire, and
// tells the strategy when the link refused a motion (on_fault with Fault::kLinkFault).
//
// Contracts every strategy keeps:
//   - Safety first: every percept is screened (limits, a flagged sample) before anything else, in
//     every activity; a stop is asked for before the fault that explains it.
//   - After on_fault() with a non-limit cause the strategy is in kFault and asks for no motion
//     until on_command(kResume); after a limit cause (force, torque, merit) in kStopped (error
//     recovery) until kResume.
//   - Bounded: one call queues at most kMaxRequestsPerCall requests; each call's cost is stated by
//     the implementation.
//   - Integers decide (core/percept.hpp units), so the host and the board decide identically.
//
// Adding a strategy: docs/architecture.md, "Adding a strategy".
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/fault.hpp"
#include "core/motion.hpp"
#include "core/percept.hpp"
#include "core/pose.hpp"
#include "core/text_writer.hpp"
#include "core/zone.hpp"
#include "platform/status.hpp"

namespace ftskill {

// A robot command addressed to the running strategy. The application maps ROBOT_COMMAND onto
// these; tare and monitor are the board's own commands and never reach a strategy.
enum class CommandKind : std::uint8_t {
  kStart = 0,    // start the task (the NNC: an insertion); option and argument as ROBOT_COMMAND's
  kStop = 1,     // operator stop: stop moving, back to idle (a latched fault stays latched)
  kResume = 2,   // the robot repositioned: leave error recovery, or clear a latched fault
  kAcquire = 3,  // (re)build the strategy's knowledge by exploring (the NNC: the ACQ-PKB)
  kForget = 4,   // clear the learned knowledge (refused while moving)
};

struct Command {
  CommandKind kind = CommandKind::kStop;
  std::uint8_t option = 0;      // ROBOT_COMMAND.Option
  std::uint32_t argument = 0;   // ROBOT_COMMAND.Argument
};

// The robot's own state, from ROBOT_HEARTBEAT.RobotState (the wire codes).
enum class RobotState : std::uint8_t { kIdle = 0, kReady = 1, kMoving = 2, kFault = 3 };

// What the strategy is doing, as FT_STATUS.Mode reports it.
enum class Activity : std::uint8_t {
  kIdle = 0,       // waiting for a command (also after a task ended)
  kInserting = 1,  // moving the robot to do the task
  kAcquiring = 2,  // moving the robot to build its knowledge
  kStopped = 3,    // error recovery: stopped by a limit, waiting for kResume
  kFault = 4,      // latched fault: stopped, waiting for kResume
};

enum class RequestKind : std::uint8_t {
  kMotion = 0,     // a motion primitive by `amount` in `phase` (FT_MOTION)
  kVelocity = 1,   // a relative velocity reference (`velocity`)
  kStiffness = 2,  // a stiffness per axis with step increments (`stiffness`)
  kStop = 3,       // stop motion now, for `fault` (kNone: an operator stop)
  kFault = 4,      // report `fault` (FT_FAULT)
  kSave = 5,       // the knowledge changed (`learned`: by one pair learned on line): save when still
  kFinished = 6,   // the task ended as asked: `phase` kExploration an acquisition (FT_STOP
                   // "acquisition complete"), any other an insertion ("insertion complete")
};

// A velocity reference in the tool frame: translations in um/s, rotations in mdeg/s.
struct VelocityReference {
  std::int32_t linear_um_s[3] = {0, 0, 0};
  std::int32_t angular_mdeg_s[3] = {0, 0, 0};
};

// Stiffness per axis (x, y, z in N/m; rx, ry, rz in mN·m/rad) and the step increments of the next
// motion (um, mdeg), for position-based impedance control.
struct StiffnessRequest {
  std::uint32_t stiffness[6] = {0, 0, 0, 0, 0, 0};
  std::int32_t step[6] = {0, 0, 0, 0, 0, 0};
};

struct Request {
  RequestKind kind = RequestKind::kMotion;
  MotionPrimitive primitive = MotionPrimitive::kNone;  // kMotion
  std::int32_t amount = 0;                             // kMotion: um (translations), mdeg (Rz)
  MotionPhase phase = MotionPhase::kAlignment;         // kMotion, kVelocity, kStiffness, kFinished
  Fault fault = Fault::kNone;                          // kStop, kFault: the cause
  bool learned = false;                                // kSave
  VelocityReference velocity;                          // kVelocity
  StiffnessRequest stiffness;                          // kStiffness
};

// The strategy's summary for FT_STATUS, FT_PROGRESS and the persist task. O(1) to make.
struct StrategyStatus {
  Activity activity = Activity::kIdle;
  Zone zone = Zone::kNone;          // of the last evaluated step
  Fault fault = Fault::kNone;       // latched cause, kNone when none
  bool motion_in_flight = false;    // the strategy waits for the robot to finish a motion
  bool in_contact = false;          // the strategy's belief (the pipeline's tare guard uses it)
  bool learning_refused = false;    // its memory was full at least once (FT_STATUS bit)
  std::uint8_t progress_half_percent = 0;  // of the task or acquisition, 0..200
  std::uint8_t knowledge_entries = 0;      // FT_STATUS.PkbCount (saturated)
  std::uint16_t learned_categories = 0;    // FT_STATUS.EkbCount
  // FT_PROGRESS: counts of the current (or last) task.
  std::uint16_t motions = 0;
  std::uint16_t alignment_motions = 0;
  std::uint16_t patterns_learned = 0;
  std::uint16_t z_minus_motions = 0;
};

// True while the strategy commands motion (a flash erase must wait).
constexpr bool moving(Activity a) { return a == Activity::kInserting || a == Activity::kAcquiring; }

class Strategy {
 public:
  static constexpr std::size_t kMaxRequestsPerCall = 4;

  // A robot command. kOk, kRefused when the current activity does not allow it, kInvalidArgument
  // or kNotSupported; nothing changes unless kOk.
  [[nodiscard]] virtual Status on_command(const Command& c, std::uint64_t now_us) = 0;
  // The robot acknowledged the strategy's motion in flight (the link matched it by sequence number).
  virtual void on_motion_done(std::uint64_t now_us) = 0;
  // ROBOT_HEARTBEAT's state changed to s.
  virtual void on_robot_state(RobotState s, std::uint64_t now_us) = 0;
  // The robot's pose (the three ROBOT_POSE frames of one sample, core/pose.hpp). A strategy that
  // needs the pose stops with a fault when none arrives in its time; the default ignores it.
  virtual void on_pose(const RobotPose&) {}
  // A fault found outside the strategy: stop and latch (limit causes: error recovery).
  virtual void on_fault(Fault cause, std::uint64_t now_us) = 0;
  // One filtered sample (tared, or carrying a fault the pipeline flagged).
  virtual void on_percept(const Percept& p) = 0;
  // A control period passed without a new sample: timeouts only.
  virtual void on_tick(std::uint64_t now_us) = 0;
  // The oldest queued request into out and true; false when none.
  virtual bool take_request(Request& out) = 0;
  virtual StrategyStatus status() const = 0;
  // Console report line `line` (0, 1, ...) into w, newline included, and true; false past the last.
  virtual bool write_report_line(std::size_t line, TextWriter& w) const = 0;

 protected:
  ~Strategy() = default;
};

}  // namespace ftskill
