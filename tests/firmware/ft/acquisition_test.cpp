// firmware/ft acquisition task: in firmware/sched's Scheduler on a FakeClock at 1 kHz and 8 kHz,
// with a front end that produces one sample per period; front-end errors, timeouts and sequence
// gaps.
#include <cstdint>
#include <deque>

#include "doubles/fake_clock.hpp"
#include "ft/acquisition.hpp"
#include "sched/scheduler.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::ft;
using ftskill::test::FakeClock;

namespace {

// A front end whose converter produces a sample every `period_us` of the fake clock (like the
// ADS131M06 with DRDY), with a scripted status for chosen samples.
class ClockedFrontEnd final : public FtFrontEnd {
 public:
  ClockedFrontEnd(const FakeClock& clock, std::uint64_t period_us) : clock_(clock), period_us_(period_us) {}
  bool data_ready() const override { return !silent_ && produced() > consumed_; }
  Status read(RawGaugeSample& out) override {
    if (!data_ready()) return Status::kEmpty;
    consumed_ = produced();  // newest wins, like a converter that overwrites unread data
    const std::uint32_t seq = static_cast<std::uint32_t>(consumed_);
    if (!script_.empty() && script_.front().first == seq) {
      const Status s = script_.front().second;
      script_.pop_front();
      if (s != Status::kOk) return s;
    }
    out = RawGaugeSample{};
    out.channels = 6;
    out.timestamp_us = clock_.now_us();
    out.sequence = seq + sequence_skew_;
    for (int i = 0; i < 6; ++i) out.counts[i] = static_cast<std::int32_t>((seq * 7 + i * 3) % 11);  // noise
    return Status::kOk;
  }
  void fail_at(std::uint32_t seq, Status s) { script_.emplace_back(seq, s); }
  void set_silent(bool silent) { silent_ = silent; }
  std::uint64_t produced() const { return clock_.now_us() / period_us_ + 1; }
  std::uint32_t sequence_skew_ = 0;

 private:
  const FakeClock& clock_;
  std::uint64_t period_us_;
  std::uint64_t consumed_ = 0;
  bool silent_ = false;
  std::deque<std::pair<std::uint32_t, Status>> script_;
};

FtConfig noise_config(float rate_hz) {
  FtConfig c;
  c.calibration = diagonal_calibration(1000.0f, 100000.0f);
  c.tare.window_samples = 100;
  c.filter.sample_rate_hz = rate_hz;
  c.health.stuck_window = 0;
  return c;
}

// The board main loop with the fake clock: idle passes jump to the next release (WFI until SysTick).
template <typename S>
void run_until(S& sched, FakeClock& clock, std::uint64_t end_us, std::uint32_t task_cost_us) {
  while (clock.now_us() < end_us) {
    if (sched.run_once()) {
      clock.advance_us(task_cost_us);
    } else {
      const std::uint64_t next = sched.next_release_us();
      clock.set_us(next > clock.now_us() ? next : clock.now_us() + 1);
    }
  }
}

void runs_in_the_scheduler_at(std::uint32_t period_us) {
  FakeClock clock;
  ClockedFrontEnd fe(clock, period_us);
  FtPipeline pipeline;
  const float rate = 1e6f / static_cast<float>(period_us);
  CHECK_TRUE(ok(pipeline.configure(noise_config(rate))));
  FtAcquisition acq(fe, clock, pipeline);
  const TaskConfig table[] = {{"ft", period_us, period_us / 2, 0, &FtAcquisition::task_entry, &acq}};
  Scheduler<1> sched(clock, table);
  const std::uint64_t duration_us = 500000;  // half a second
  run_until(sched, clock, duration_us, 5);
  const std::uint32_t periods = static_cast<std::uint32_t>(duration_us / period_us);
  CHECK_EQUAL(periods, sched.status(0).runs);
  CHECK_EQUAL(0u, sched.status(0).skipped);
  CHECK_EQUAL(periods, acq.counters().samples);
  CHECK_EQUAL(0u, acq.counters().lost_samples);
  CHECK_EQUAL(0u, acq.counters().timeouts);
  CHECK_EQUAL(periods, pipeline.counters().samples);
  CHECK_EQUAL(periods - 99, pipeline.counters().valid);  // all but the startup tare window
  CHECK_TRUE(acq.latest().valid);
  CHECK_TRUE(acq.latched_fault() == FtFault::kNone);
}

}  // namespace

TEST_GROUP(Acquisition) {
  FakeClock clock;
};

TEST(Acquisition, RunsInTheSchedulerAtOneKilohertz) { runs_in_the_scheduler_at(1000); }

TEST(Acquisition, RunsInTheSchedulerAtEightKilohertz) { runs_in_the_scheduler_at(125); }

TEST(Acquisition, SlowTaskCountsTheConverterSamplesItMissedAsLost) {
  // Converter at 8 kHz, task at 1 kHz reading one sample a step: 7 of 8 are lost.
  ClockedFrontEnd fe(clock, 125);
  FtPipeline pipeline;
  CHECK_TRUE(ok(pipeline.configure(noise_config(1000.0f))));
  FtAcquisition acq(fe, clock, pipeline);
  for (int k = 0; k < 10; ++k) {
    acq.step();
    clock.advance_us(1000);
  }
  CHECK_EQUAL(10u, acq.counters().samples);
  CHECK_EQUAL(9u * 7u, acq.counters().lost_samples);
}

TEST(Acquisition, CrcErrorProducesAFaultedOutputAndLatches) {
  ClockedFrontEnd fe(clock, 1000);
  fe.fail_at(3, Status::kCrcError);
  FtPipeline pipeline;
  CHECK_TRUE(ok(pipeline.configure(noise_config(1000.0f))));
  FtAcquisition acq(fe, clock, pipeline);
  for (int k = 0; k < 5; ++k) {
    acq.step();
    if (k == 2) {
      CHECK_TRUE(acq.latest().fault == FtFault::kFrontEndCrc);
      CHECK_FALSE(acq.latest().valid);
    }
    clock.advance_us(1000);
  }
  CHECK_EQUAL(1u, acq.counters().crc_errors);
  CHECK_EQUAL(1u, pipeline.counters().faults[static_cast<int>(FtFault::kFrontEndCrc)]);
  CHECK_TRUE(acq.latched_fault() == FtFault::kFrontEndCrc);
  CHECK_TRUE(acq.latest().fault == FtFault::kNone);  // the next samples are fine again
  acq.clear_latched_fault();
  CHECK_TRUE(acq.latched_fault() == FtFault::kNone);
}

TEST(Acquisition, SilentFrontEndRaisesDataReadyTimeoutOncePerTimeout) {
  ClockedFrontEnd fe(clock, 1000);
  FtPipeline pipeline;
  CHECK_TRUE(ok(pipeline.configure(noise_config(1000.0f))));
  AcquisitionConfig cfg;
  cfg.data_ready_timeout_us = 5000;
  FtAcquisition acq(fe, clock, pipeline, cfg);
  acq.step();
  fe.set_silent(true);
  for (int k = 0; k < 12; ++k) {  // 12 ms of silence: timeouts at 5 and 10 ms
    clock.advance_us(1000);
    acq.step();
  }
  CHECK_EQUAL(2u, acq.counters().timeouts);
  CHECK_TRUE(acq.latest().fault == FtFault::kDataReadyTimeout);
  CHECK_TRUE(acq.latched_fault() == FtFault::kDataReadyTimeout);
  fe.set_silent(false);
  clock.advance_us(1000);
  acq.step();
  CHECK_TRUE(acq.latest().fault == FtFault::kNone);
}

TEST(Acquisition, FrontEndTimeoutAndIoErrorAreTheirOwnFaults) {
  ClockedFrontEnd fe(clock, 1000);
  fe.fail_at(2, Status::kTimeout);
  fe.fail_at(3, Status::kIoError);
  FtPipeline pipeline;
  CHECK_TRUE(ok(pipeline.configure(noise_config(1000.0f))));
  FtAcquisition acq(fe, clock, pipeline);
  acq.step();
  clock.advance_us(1000);
  acq.step();
  CHECK_TRUE(acq.latest().fault == FtFault::kDataReadyTimeout);
  clock.advance_us(1000);
  acq.step();
  CHECK_TRUE(acq.latest().fault == FtFault::kFrontEndError);
  CHECK_EQUAL(1u, acq.counters().timeouts);
  CHECK_EQUAL(1u, acq.counters().io_errors);
}

TEST(Acquisition, SequenceGoingBackwardsIsCountedOutOfOrder) {
  ClockedFrontEnd fe(clock, 1000);
  FtPipeline pipeline;
  CHECK_TRUE(ok(pipeline.configure(noise_config(1000.0f))));
  FtAcquisition acq(fe, clock, pipeline);
  fe.sequence_skew_ = 10;
  acq.step();
  clock.advance_us(1000);
  fe.sequence_skew_ = 0;  // the next sample's sequence number is 2, below the last (11)
  acq.step();
  CHECK_EQUAL(1u, acq.counters().out_of_order);
  CHECK_EQUAL(2u, acq.counters().samples);
}
