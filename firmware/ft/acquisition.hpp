// firmware/ft/acquisition.hpp — the acquisition task: polls a front end, runs the pipeline, keeps
// the latest output and the counters.
//
// Integration: the composition root owns one FtFrontEnd (drivers/ads131m06 on the board, a
// Net F/T, replay or simulated source on Linux), one FtPipeline (configured) and one
// FtAcquisition, and puts a task into its scheduler table:
//   {"ft", 1000 /* or 125 for 8 kHz */, 100, 0, &FtAcquisition::task_entry, &acquisition}
// step() reads at most `max_reads_per_step` samples (the newest wins), so its time is bounded.
// Front-end results: kOk -> process(); kEmpty -> nothing; kCrcError -> a kFrontEndCrc faulted
// output; kTimeout -> kDataReadyTimeout; anything else -> kFrontEndError. When no sample arrives
// for `data_ready_timeout_us` a kDataReadyTimeout output is produced (again every timeout).
// Sequence numbers: a jump of more than 1 counts the missing samples as lost, a step backwards
// as out of order (the sample is still processed).
// The first fault is latched (latched_fault()) until clear_latched_fault(): the safety task reads
// it, so a fault lasting one sample between two of its runs is never missed.
// Thread model: one thread (the task). Cost: step() = max_reads_per_step x (read + process()).
#pragma once

#include <cstdint>

#include "ft/pipeline.hpp"
#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"

namespace ftskill::ft {

struct AcquisitionConfig {
  std::uint32_t data_ready_timeout_us = 5000;  // > 0
  std::uint8_t max_reads_per_step = 1;         // >= 1
};

struct AcquisitionCounters {
  std::uint32_t steps = 0;
  std::uint32_t samples = 0;        // samples read and processed
  std::uint32_t empty_reads = 0;    // data ready said yes but read gave kEmpty, or not ready
  std::uint32_t crc_errors = 0;
  std::uint32_t timeouts = 0;       // front-end kTimeout plus data-ready timeouts
  std::uint32_t io_errors = 0;
  std::uint32_t lost_samples = 0;   // sequence gaps
  std::uint32_t out_of_order = 0;
  std::uint32_t outputs = 0;        // outputs produced (valid or not); latest() changed this often
};

class FtAcquisition {
 public:
  // config out of range (timeout 0, reads 0) is a contract violation.
  FtAcquisition(FtFrontEnd& front_end, const Clock& clock, FtPipeline& pipeline, AcquisitionConfig config = {});
  FtAcquisition(const FtAcquisition&) = delete;
  FtAcquisition& operator=(const FtAcquisition&) = delete;

  void step();
  static void task_entry(void* self) { static_cast<FtAcquisition*>(self)->step(); }

  const FtOutput& latest() const { return latest_; }
  const AcquisitionCounters& counters() const { return counters_; }
  FtFault latched_fault() const { return latched_; }
  void clear_latched_fault() { latched_ = FtFault::kNone; }
  FtPipeline& pipeline() { return pipeline_; }
  const FtPipeline& pipeline() const { return pipeline_; }

 private:
  void publish(const FtOutput& out);

  FtFrontEnd& front_end_;
  const Clock& clock_;
  FtPipeline& pipeline_;
  AcquisitionConfig config_;
  FtOutput latest_{};
  AcquisitionCounters counters_{};
  FtFault latched_ = FtFault::kNone;
  std::uint64_t last_sample_us_ = 0;   // last sample, or last timeout report
  bool started_ = false;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
};

}  // namespace ftskill::ft
