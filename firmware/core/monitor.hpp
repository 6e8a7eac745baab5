// firmware/core/monitor.hpp — the seam for what watches the process beside the strategy: a monitor
// sees every filtered sample and every completed step, reports what it sees, and may ask for a stop
// or veto learning from the current sample. Any number run beside the one strategy (up to
// Application::kMaxMonitors), in every activity, in the order they were attached.
//
// Contracts every monitor keeps:
//   - It never moves the robot and never touches the bus: its stop is the strategy's stop (the
//     application hands the cause to Strategy::on_fault before the sample reaches the strategy),
//     its reports go to the link or the console through the application.
//   - on_percept is bounded per sample (the implementation states the cost; the control task's
//     budget holds the strategy and every monitor).
//   - Integers decide, as for strategies (core/percept.hpp units).
//
// Adding a monitor: docs/architecture.md, "Adding a monitor".
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/fault.hpp"
#include "core/motion.hpp"
#include "core/percept.hpp"
#include "core/text_writer.hpp"

namespace ftskill {

// What a monitor says about one sample.
struct MonitorVerdict {
  bool veto_learning = false;  // the strategy learns nothing from a measurement with this sample
  Fault stop = Fault::kNone;   // kNone: carry on; otherwise stop motion for this cause
};

// A step the robot completed: the strategy's motion it acknowledged.
struct CompletedStep {
  std::uint64_t time_us = 0;
  MotionPrimitive primitive = MotionPrimitive::kNone;
  MotionPhase phase = MotionPhase::kAlignment;
  std::int32_t amount = 0;  // um or mdeg, as requested
};

// One report of a monitor, for the bus (a monitor frame) or the console.
struct MonitorReport {
  std::uint8_t monitor = 0;    // index of the monitor (attach order)
  std::uint16_t unit = 0;      // what it matched (a map unit, a rule), monitor-defined
  std::uint16_t state = 0;     // what it names (a contact state, a quality class), monitor-defined
  std::uint32_t distance = 0;  // how far from what it knows, monitor-defined units
  std::uint8_t flags = 0;      // monitor-defined (unknown state, timing alarm)
};

class Monitor {
 public:
  // One filtered sample (tared, or carrying a fault the pipeline flagged).
  virtual MonitorVerdict on_percept(const Percept& p) = 0;
  // A step the robot completed.
  virtual void on_step(const CompletedStep& s) = 0;
  // The oldest queued report into out and true; false when none. The application drains after
  // every on_percept and on_step.
  virtual bool take_report(MonitorReport& out) = 0;
  // Console report line `line` (0, 1, ...) into w, newline included, and true; false past the last.
  virtual bool write_report_line(std::size_t line, TextWriter& w) const = 0;

 protected:
  ~Monitor() = default;
};

}  // namespace ftskill
