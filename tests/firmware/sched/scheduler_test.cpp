// firmware/sched: periods honoured, overruns and skips counted, the safety task never starved.
#include <cstdint>
#include <vector>

#include "doubles/fake_clock.hpp"
#include "sched/scheduler.hpp"
#include "support/contract_expect.hpp"

#include "CppUTest/TestHarness.h"

using ftskill::Scheduler;
using ftskill::TaskConfig;
using ftskill::test::FakeClock;

namespace {

// A task that records when it ran and takes `cost_us` of simulated time.
struct Probe {
  FakeClock* clock = nullptr;
  std::uint32_t cost_us = 0;
  char tag = '?';
  std::vector<std::uint64_t> started;
  std::vector<char>* trace = nullptr;

  static void run(void* self) {
    auto* p = static_cast<Probe*>(self);
    p->started.push_back(p->clock->now_us());
    if (p->trace != nullptr) p->trace->push_back(p->tag);
    p->clock->advance_us(p->cost_us);
  }
};

// Drive a scheduler as a board main loop would, with the fake clock: idle passes jump to the next
// release (the WFI until SysTick).
template <typename S>
void run_until(S& sched, FakeClock& clock, std::uint64_t end_us) {
  while (clock.now_us() < end_us) {
    if (!sched.run_once()) {
      std::uint64_t next = sched.next_release_us();
      clock.set_us(next > clock.now_us() ? next : clock.now_us() + 1);
    }
  }
}

}  // namespace

TEST_GROUP(Scheduler) {
  FakeClock clock;
  Probe fast, slow;

  void setup() override {
    fast = Probe{&clock, 10, 'S', {}, nullptr};
    slow = Probe{&clock, 10, 'w', {}, nullptr};
  }
};

TEST(Scheduler, ValidTableCheckRefusesBadEntries) {
  constexpr TaskConfig good[] = {{"a", 1000, 100, 0, &Probe::run, nullptr}};
  constexpr TaskConfig zero_period[] = {{"a", 0, 100, 0, &Probe::run, nullptr}};
  constexpr TaskConfig budget_over_period[] = {{"a", 1000, 2000, 0, &Probe::run, nullptr}};
  constexpr TaskConfig no_entry[] = {{"a", 1000, 100, 0, nullptr, nullptr}};
  static_assert(ftskill::valid_task_table(good));
  static_assert(!ftskill::valid_task_table(zero_period));
  static_assert(!ftskill::valid_task_table(budget_over_period));
  static_assert(!ftskill::valid_task_table(no_entry));
  CHECK_TRUE(ftskill::valid_task_table(good));
}

TEST(Scheduler, PeriodsAreHonouredWithoutDrift) {
  const TaskConfig table[] = {{"fast", 1000, 200, 0, &Probe::run, &fast},
                              {"slow", 10000, 200, 1, &Probe::run, &slow}};
  Scheduler<2> sched(clock, table);
  run_until(sched, clock, 100000);

  CHECK_EQUAL(100u, sched.status(0).runs);
  CHECK_EQUAL(10u, sched.status(1).runs);
  // Releases at exact multiples of the period; run time never shifts the next release.
  for (std::size_t i = 0; i < fast.started.size(); ++i) {
    CHECK_TRUE(fast.started[i] >= i * 1000u);
    CHECK_TRUE(fast.started[i] < i * 1000u + 100u);
  }
  for (std::size_t i = 0; i < slow.started.size(); ++i) {
    CHECK_TRUE(slow.started[i] >= i * 10000u);
    CHECK_TRUE(slow.started[i] < i * 10000u + 100u);
  }
  CHECK_EQUAL(0u, sched.status(0).overruns);
  CHECK_EQUAL(0u, sched.status(0).skipped);
  CHECK_EQUAL(10u, sched.status(0).worst_run_us);
}

TEST(Scheduler, OverrunIsCountedAndWorstCaseRecorded) {
  slow.cost_us = 700;  // budget 500
  const TaskConfig table[] = {{"slow", 10000, 500, 0, &Probe::run, &slow}};
  Scheduler<1> sched(clock, table);
  run_until(sched, clock, 50000);

  CHECK_EQUAL(5u, sched.status(0).runs);
  CHECK_EQUAL(5u, sched.status(0).overruns);
  CHECK_EQUAL(700u, sched.status(0).worst_run_us);
  CHECK_EQUAL(700u, sched.status(0).last_run_us);
}

TEST(Scheduler, ReleasesMissedWhileBlockedAreCountedAsSkippedNotBurst) {
  fast.cost_us = 10;
  slow.cost_us = 4500;  // blocks the 1 ms task for four and a half periods
  const TaskConfig table[] = {{"fast", 1000, 200, 0, &Probe::run, &fast},
                              {"slow", 20000, 5000, 1, &Probe::run, &slow}};
  Scheduler<2> sched(clock, table);
  run_until(sched, clock, 20000);

  const auto& st = sched.status(0);
  // Every release either ran or was counted skipped: 20 releases in [0, 20 ms).
  CHECK_EQUAL(20u, st.runs + st.skipped);
  CHECK_TRUE(st.skipped >= 3u);
  // After the block the fast task runs once for the latest release, not a burst of catch-up runs.
  for (std::size_t i = 1; i < fast.started.size(); ++i) {
    CHECK_TRUE(fast.started[i] - fast.started[i - 1] >= 10u);
    CHECK_TRUE(fast.started[i] / 1000u != fast.started[i - 1] / 1000u);
  }
}

TEST(Scheduler, SlowTasksCannotStarveTheSafetyTask) {
  // Two slow low-priority tasks are both due; the safety task must run between them, every time.
  std::vector<char> trace;
  Probe safety{&clock, 5, 'S', {}, &trace};
  Probe slow_a{&clock, 3000, 'a', {}, &trace};
  Probe slow_b{&clock, 3000, 'b', {}, &trace};
  const TaskConfig table[] = {{"slow_a", 5000, 4000, 2, &Probe::run, &slow_a},
                              {"safety", 1000, 100, 0, &Probe::run, &safety},
                              {"slow_b", 5000, 4000, 2, &Probe::run, &slow_b}};
  Scheduler<3> sched(clock, table);
  run_until(sched, clock, 50000);

  CHECK_TRUE(slow_a.started.size() >= 5u);
  CHECK_TRUE(slow_b.started.size() >= 5u);
  for (std::size_t i = 1; i < trace.size(); ++i) {
    const bool two_slow_in_a_row = trace[i] != 'S' && trace[i - 1] != 'S';
    CHECK_FALSE_TEXT(two_slow_in_a_row, "a slow task ran while the due safety task waited");
  }
  // The safety task waits at most one slow task's run time (3 ms) after its release.
  for (std::uint64_t t : safety.started) {
    const std::uint64_t release = t / 1000u * 1000u;
    CHECK_TRUE(t - release <= 3000u + 10u);
  }
}

TEST(Scheduler, EqualPrioritiesRunInTableOrder) {
  std::vector<char> trace;
  Probe a{&clock, 1, 'a', {}, &trace};
  Probe b{&clock, 1, 'b', {}, &trace};
  const TaskConfig table[] = {{"a", 1000, 100, 1, &Probe::run, &a}, {"b", 1000, 100, 1, &Probe::run, &b}};
  Scheduler<2> sched(clock, table);
  run_until(sched, clock, 3000);
  const std::vector<char> expected{'a', 'b', 'a', 'b', 'a', 'b'};
  CHECK_TRUE(trace == expected);
}

namespace {
struct WatchdogSpy final : ftskill::Watchdog {
  ftskill::Status start(std::uint32_t) override { return ftskill::Status::kOk; }
  void kick() override { ++kicks; }
  int kicks = 0;
};
}  // namespace

TEST(Scheduler, KicksTheWatchdogOnEveryPassAndCountsIdlePasses) {
  WatchdogSpy dog;
  const TaskConfig table[] = {{"fast", 1000, 200, 0, &Probe::run, &fast}};
  Scheduler<1> sched(clock, table, &dog);
  CHECK_TRUE(sched.run_once());   // due at start
  CHECK_FALSE(sched.run_once());  // next release at 1 ms
  CHECK_EQUAL(2, dog.kicks);
  CHECK_EQUAL(2u, sched.counters().passes);
  CHECK_EQUAL(1u, sched.counters().idle_passes);
  CHECK_EQUAL(1000u, sched.next_release_us());
}

// The violation leaves the test (as reset leaves the board); teardown checks it was raised.
TEST_GROUP(SchedulerContract) {
  FakeClock clock;
  Probe fast{&clock, 10, 'S', {}, nullptr};
  void setup() override { ftskill::test::reset_contract_violations(); }
  void teardown() override { CHECK_EQUAL(1, ftskill::test::contract_violations()); }
};

TEST(SchedulerContract, StatusOfAnUnknownTaskIsAContractViolation) {
  const TaskConfig table[] = {{"fast", 1000, 200, 0, &Probe::run, &fast}};
  Scheduler<1> sched(clock, table);
  ftskill::test::expect_contract_violation();
  (void)sched.status(1);
  FAIL("not reached: status(1) must violate its contract");
}
