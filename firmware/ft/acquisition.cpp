#include "ft/acquisition.hpp"

#include "core/contract.hpp"

namespace ftskill::ft {

FtAcquisition::FtAcquisition(FtFrontEnd& front_end, const Clock& clock, FtPipeline& pipeline, AcquisitionConfig config)
    : front_end_(front_end), clock_(clock), pipeline_(pipeline), config_(config) {
  FTSKILL_EXPECT(config.data_ready_timeout_us > 0 && config.max_reads_per_step > 0);
}

void FtAcquisition::publish(const FtOutput& out) {
  latest_ = out;
  ++counters_.outputs;
  if (out.fault != FtFault::kNone && latched_ == FtFault::kNone) latched_ = out.fault;
}

void FtAcquisition::step() {
  ++counters_.steps;
  const std::uint64_t now = clock_.now_us();
  if (!started_) {
    started_ = true;
    last_sample_us_ = now;
  }
  bool got = false;
  for (std::uint8_t i = 0; i < config_.max_reads_per_step; ++i) {
    if (!front_end_.data_ready()) {
      if (i == 0) ++counters_.empty_reads;
      break;
    }
    RawGaugeSample sample;
    const Status s = front_end_.read(sample);
    if (s == Status::kEmpty) {
      ++counters_.empty_reads;
      break;
    }
    got = true;
    last_sample_us_ = now;
    if (s == Status::kOk) {
      if (have_sequence_) {
        const std::uint32_t delta = sample.sequence - last_sequence_;
        if (static_cast<std::int32_t>(delta) <= 0) {
          ++counters_.out_of_order;
        } else {
          counters_.lost_samples += delta - 1;
        }
      }
      if (!have_sequence_ || static_cast<std::int32_t>(sample.sequence - last_sequence_) > 0) last_sequence_ = sample.sequence;
      have_sequence_ = true;
      ++counters_.samples;
      publish(pipeline_.process(sample));
    } else if (s == Status::kCrcError) {
      ++counters_.crc_errors;
      publish(pipeline_.report_fault(FtFault::kFrontEndCrc, now));
    } else if (s == Status::kTimeout) {
      ++counters_.timeouts;
      publish(pipeline_.report_fault(FtFault::kDataReadyTimeout, now));
    } else {
      ++counters_.io_errors;
      publish(pipeline_.report_fault(FtFault::kFrontEndError, now));
    }
  }
  if (!got && now - last_sample_us_ >= config_.data_ready_timeout_us) {
    ++counters_.timeouts;
    last_sample_us_ = now;
    publish(pipeline_.report_fault(FtFault::kDataReadyTimeout, now));
  }
}

}  // namespace ftskill::ft
