// firmware/sched/scheduler.hpp — cooperative run-to-completion scheduler with a constant task table.
//
// Integration: the composition root defines a `constexpr TaskConfig table[]` (name, period,
// time budget, priority, entry point), checks it with `static_assert(valid_task_table(table))`,
// and owns one `Scheduler<N>` built from it and a Clock. Its main loop calls run_once() forever
// and idles (WFI on the board) while run_once() returns false.
//
// Semantics, per call of run_once():
//   - among the tasks whose release time has come, the most urgent runs to completion
//     (lowest priority value; equal priorities in table order). At most one task runs per call,
//     so after any task returns the most urgent due task is chosen again: a slow task delays the
//     safety task by at most its own run time, it can never run twice while the safety task waits.
//   - run time is measured with the injected Clock; over budget counts an overrun.
//   - a task's next release is its previous release plus its period (no drift). When a task is so
//     late that whole periods have passed, those releases are counted as skipped and only the
//     latest is kept: the task runs once, as soon as it can, instead of in a burst.
//   - the watchdog, when given, is kicked on every call: a task that never returns starves it and
//     the board resets.
// Thread model: one thread (the main loop); interrupts only move the clock.
// Cost: run_once() is O(N) comparisons plus the task; no allocation. Memory: N x TaskStatus.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/clock.hpp"
#include "platform/watchdog.hpp"

namespace ftskill {

struct TaskConfig {
  const char* name;          // for the status API and consoles
  std::uint32_t period_us;   // release period, > 0
  std::uint32_t budget_us;   // allowed run time per release, 0 < budget <= period
  std::uint8_t priority;     // 0 = most urgent
  void (*run)(void* context);
  void* context;
};

struct TaskStatus {
  std::uint32_t runs = 0;
  std::uint32_t overruns = 0;       // runs that took longer than budget_us
  std::uint32_t skipped = 0;        // releases that passed without a run
  std::uint32_t last_run_us = 0;
  std::uint32_t worst_run_us = 0;   // worst-case measured run time since boot
  std::uint64_t next_release_us = 0;
};

struct SchedulerCounters {
  std::uint64_t passes = 0;       // calls of run_once()
  std::uint64_t idle_passes = 0;  // calls in which no task was due
};

// True when every entry of the table is usable: named, entry point set, 0 < budget <= period.
template <std::size_t N>
constexpr bool valid_task_table(const TaskConfig (&table)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    const TaskConfig& t = table[i];
    if (t.name == nullptr || t.run == nullptr || t.period_us == 0 || t.budget_us == 0 ||
        t.budget_us > t.period_us) {
      return false;
    }
  }
  return N > 0;
}

// The non-template engine; use Scheduler<N> below, which owns the status storage.
class SchedulerCore {
 public:
  SchedulerCore(const Clock& clock, const TaskConfig* table, TaskStatus* status, std::size_t count,
                Watchdog* watchdog);

  // Run the most urgent due task, if any. Returns true when a task ran.
  bool run_once();
  // Earliest release time of any task (microseconds, on the injected clock).
  std::uint64_t next_release_us() const;

  std::size_t task_count() const { return count_; }
  const TaskConfig& config(std::size_t index) const;  // index < task_count(), else contract violation
  const TaskStatus& status(std::size_t index) const;  // index < task_count(), else contract violation
  const SchedulerCounters& counters() const { return counters_; }

 private:
  void drop_stale_releases(std::size_t index, std::uint64_t now_us);

  const Clock& clock_;
  const TaskConfig* table_;
  TaskStatus* status_;
  std::size_t count_;
  Watchdog* watchdog_;
  SchedulerCounters counters_;
};

template <std::size_t N>
class Scheduler : public SchedulerCore {
 public:
  Scheduler(const Clock& clock, const TaskConfig (&table)[N], Watchdog* watchdog = nullptr)
      : SchedulerCore(clock, table, status_storage_, N, watchdog) {}

 private:
  TaskStatus status_storage_[N];
};

}  // namespace ftskill
