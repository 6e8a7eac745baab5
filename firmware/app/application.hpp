// firmware/app/application.hpp — the firmware core as both ports run it.
//
// The composition roots (ports/stm32f405/main.cpp, ports/linux) build one Application from their
// concrete Clock, console and Watchdog and then call step() forever. Everything the board does
// runs as a task of the scheduler owned here; the task table is constant (kTaskSpecs) and checked
// at compile time.
//
// Tasks (priority 0 is the most urgent):
//   safety     1 ms, budget 200 us, priority 0 — the safe-state supervisor; later issues add the
//                                                 force/torque limits, sensor faults and heartbeat
//                                                 supervision here, ahead of everything else.
//   heartbeat 100 ms, budget 100 us, priority 2 — counts the board's alive heartbeat.
//   report   1000 ms, budget 2000 us, priority 3 — writes the task counters to the console.
//
// Cost: step() is one scheduler pass (O(tasks)) plus at most one task. No allocation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/clock.hpp"
#include "platform/serial_port.hpp"
#include "platform/watchdog.hpp"
#include "sched/scheduler.hpp"

namespace ftskill {

struct TaskSpec {
  const char* name;
  std::uint32_t period_us;
  std::uint32_t budget_us;
  std::uint8_t priority;
};

class Application {
 public:
  static constexpr TaskSpec kTaskSpecs[] = {
      {"safety", 1000, 200, 0},
      {"heartbeat", 100000, 100, 2},
      {"report", 1000000, 2000, 3},
  };
  static constexpr std::size_t kTaskCount = sizeof(kTaskSpecs) / sizeof(kTaskSpecs[0]);

  // report_to_console: whether the periodic report task writes to the console (the QEMU smoke
  // run and `ftskill run --quiet` print only the final report).
  Application(const Clock& clock, SerialPort& console, Watchdog* watchdog, bool report_to_console = true);

  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  // One scheduler pass. Returns true when a task ran, false when the caller may idle until
  // next_release_us().
  bool step() { return scheduler_.run_once(); }
  std::uint64_t next_release_us() const { return scheduler_.next_release_us(); }

  // Write one line per task with its counters to the console:
  //   task NAME runs=N overruns=N skipped=N worst_us=N budget_us=N period_us=N
  void write_report();

  const SchedulerCore& scheduler() const { return scheduler_; }
  std::uint32_t heartbeats() const { return heartbeats_; }

 private:
  static void safety_entry(void* self);
  static void heartbeat_entry(void* self);
  static void report_entry(void* self);
  void write_line(const char* text, std::size_t len);

  const Clock& clock_;
  SerialPort& console_;
  bool report_to_console_;
  std::uint32_t heartbeats_ = 0;
  std::uint32_t safety_checks_ = 0;
  TaskConfig tasks_[kTaskCount];
  Scheduler<kTaskCount> scheduler_;
};

}  // namespace ftskill
