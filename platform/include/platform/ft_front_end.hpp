// platform/ft_front_end.hpp — the source of raw strain-gauge samples (an ADC on SPI, a Net F/T,
// a recorded trace, the simulation). Counts are raw: calibration happens in firmware/ft.
#pragma once

#include <cstdint>

#include "platform/status.hpp"

namespace ftskill {

struct RawGaugeSample {
  static constexpr std::uint8_t kMaxChannels = 8;

  std::uint64_t timestamp_us = 0;          // when the sample was taken (receiver's clock)
  std::int32_t counts[kMaxChannels] = {};  // signed gauge counts, channel 0 first
  std::uint8_t channels = 0;               // how many entries of counts are valid (<= 8)
  std::uint32_t sequence = 0;              // front-end sequence number, for loss detection
  std::uint16_t device_status = 0;         // the front end's own status word (e.g. ADS131M06 STATUS)
};

class FtFrontEnd {
 public:
  // True when a new sample can be read without waiting (data-ready asserted / packet queued).
  virtual bool data_ready() const = 0;
  // Read the newest sample. kEmpty when none is ready, kCrcError when the frame failed its check
  // (the sample is dropped), kTimeout when the device stopped answering. Never blocks.
  virtual Status read(RawGaugeSample& out) = 0;

 protected:
  ~FtFrontEnd() = default;
};

}  // namespace ftskill
