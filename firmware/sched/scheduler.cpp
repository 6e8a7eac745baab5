#include "sched/scheduler.hpp"

#include "core/contract.hpp"

namespace ftskill {

SchedulerCore::SchedulerCore(const Clock& clock, const TaskConfig* table, TaskStatus* status,
                             std::size_t count, Watchdog* watchdog)
    : clock_(clock), table_(table), status_(status), count_(count), watchdog_(watchdog) {
  FTSKILL_EXPECT(table != nullptr && status != nullptr && count > 0);
  const std::uint64_t now = clock_.now_us();
  for (std::size_t i = 0; i < count_; ++i) {
    FTSKILL_EXPECT(table_[i].run != nullptr && table_[i].period_us > 0);
    status_[i] = TaskStatus{};
    status_[i].next_release_us = now;  // every task is due at start
  }
}

bool SchedulerCore::run_once() {
  ++counters_.passes;
  if (watchdog_ != nullptr) watchdog_->kick();

  const std::uint64_t now = clock_.now_us();
  std::size_t chosen = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    if (status_[i].next_release_us > now) continue;
    if (chosen == count_ || table_[i].priority < table_[chosen].priority) chosen = i;
  }
  if (chosen == count_) {
    ++counters_.idle_passes;
    return false;
  }

  const TaskConfig& task = table_[chosen];
  TaskStatus& st = status_[chosen];
  drop_stale_releases(chosen, now);  // run for the latest release only
  const std::uint64_t start = clock_.now_us();
  task.run(task.context);
  const std::uint64_t end = clock_.now_us();

  const std::uint64_t elapsed = end - start;
  st.last_run_us = elapsed > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(elapsed);
  if (st.last_run_us > st.worst_run_us) st.worst_run_us = st.last_run_us;
  if (elapsed > task.budget_us) ++st.overruns;
  ++st.runs;
  st.next_release_us += task.period_us;
  drop_stale_releases(chosen, end);  // the run itself may have outlasted whole periods
  return true;
}

void SchedulerCore::drop_stale_releases(std::size_t index, std::uint64_t now_us) {
  TaskStatus& st = status_[index];
  if (st.next_release_us > now_us) return;
  // Releases older than the latest one that has come are counted as skipped, not run in a burst.
  const std::uint64_t period = table_[index].period_us;
  const std::uint64_t missed = (now_us - st.next_release_us) / period;
  st.skipped += static_cast<std::uint32_t>(missed);
  st.next_release_us += missed * period;
}

std::uint64_t SchedulerCore::next_release_us() const {
  std::uint64_t earliest = status_[0].next_release_us;
  for (std::size_t i = 1; i < count_; ++i) {
    if (status_[i].next_release_us < earliest) earliest = status_[i].next_release_us;
  }
  return earliest;
}

const TaskConfig& SchedulerCore::config(std::size_t index) const {
  FTSKILL_EXPECT(index < count_);
  return table_[index];
}

const TaskStatus& SchedulerCore::status(std::size_t index) const {
  FTSKILL_EXPECT(index < count_);
  return status_[index];
}

}  // namespace ftskill
