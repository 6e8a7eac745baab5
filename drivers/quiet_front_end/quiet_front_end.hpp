// drivers/quiet_front_end/quiet_front_end.hpp — an FtFrontEnd with no sensor behind it: zero
// counts on six channels, one sample a millisecond of the clock it is given. The QEMU smoke
// image's front end (QEMU's netduinoplus2 has no SPI ADC): the pipeline tares, filters and
// reports a quiet sensor, so every task runs as it would on the board.
//
//   data_ready()  true from the first call on, then again once the clock has passed the next
//                 whole millisecond after the last read.
//   read()        kEmpty when not ready (out unchanged); otherwise kOk and a sample with six
//                 channels of 0 counts, device status 0, timestamp_us = the clock's now, and
//                 sequence 0, 1, 2, ... (wrapping at 2^32).
// A late read skips the milliseconds it missed (one sample, never a burst), as a real front end
// that overwrote its unread conversion would.
// Thread model: one caller. Cost: O(1), no allocation; the object holds 12 bytes and a reference.
#pragma once

#include <cstdint>

#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"

namespace ftskill::quiet {

class QuietFrontEnd final : public FtFrontEnd {
 public:
  explicit QuietFrontEnd(const Clock& clock) : clock_(clock) {}

  bool data_ready() const override { return clock_.now_us() >= next_us_; }
  Status read(RawGaugeSample& out) override {
    if (!data_ready()) return Status::kEmpty;
    out = RawGaugeSample{};
    out.timestamp_us = clock_.now_us();
    out.channels = 6;
    out.sequence = sequence_++;
    next_us_ = (clock_.now_us() / 1000u + 1u) * 1000u;
    return Status::kOk;
  }

 private:
  const Clock& clock_;
  std::uint64_t next_us_ = 0;
  std::uint32_t sequence_ = 0;
};

}  // namespace ftskill::quiet
