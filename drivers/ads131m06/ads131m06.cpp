#include "ads131m06/ads131m06.hpp"

#include "core/crc.hpp"

namespace ftskill::ads131m06 {

namespace {

// Both "nobody drives DOUT" patterns: a floating line reads as all ones or all zeros.
bool no_device(const std::uint8_t (&rx)[kFrameBytes]) {
  bool zeros = true, ones = true;
  for (std::uint8_t b : rx) {
    zeros = zeros && b == 0x00;
    ones = ones && b == 0xFF;
  }
  return zeros || ones;
}

}  // namespace

std::uint16_t gain1_value(const Config& c) {
  return static_cast<std::uint16_t>((c.gain_code[0] & 7u) | ((c.gain_code[1] & 7u) << 4) |
                                    ((c.gain_code[2] & 7u) << 8) | ((c.gain_code[3] & 7u) << 12));
}
std::uint16_t gain2_value(const Config& c) {
  return static_cast<std::uint16_t>((c.gain_code[4] & 7u) | ((c.gain_code[5] & 7u) << 4));
}

Status Ads131m06::exchange(std::uint16_t command, std::uint16_t data, std::uint8_t (&rx)[kFrameBytes]) {
  std::uint8_t tx[kFrameBytes] = {};
  tx[0] = static_cast<std::uint8_t>(command >> 8);
  tx[1] = static_cast<std::uint8_t>(command & 0xFF);
  tx[3] = static_cast<std::uint8_t>(data >> 8);
  tx[4] = static_cast<std::uint8_t>(data & 0xFF);
  ++counters_.frames;
  if (spi_.transfer(tx, rx, kFrameBytes) != Status::kOk) {
    ++counters_.bus_errors;
    return Status::kIoError;
  }
  if (no_device(rx)) {
    ++counters_.no_response;
    return Status::kTimeout;
  }
  const std::uint16_t crc = crc16_ccitt(rx, kFrameBytes - kWordBytes);
  if (crc != frame_word16(rx, kFrameWords - 1)) {
    ++counters_.crc_errors;
    return Status::kCrcError;
  }
  return Status::kOk;
}

Status Ads131m06::init(const Config& config) {
  for (std::uint8_t g : config.gain_code) {
    if (g > 7) return Status::kInvalidArgument;
  }
  if (static_cast<std::uint8_t>(config.osr) > static_cast<std::uint8_t>(Osr::k8192)) return Status::kInvalidArgument;
  struct Step {
    std::uint16_t command;
    std::uint16_t data;
  };
  // Each frame's response carries the answer to the previous frame's command.
  const Step steps[] = {{rreg(kRegId), 0},
                        {wreg(kRegMode), mode_value()},
                        {wreg(kRegClock), clock_value(config.osr)},
                        {wreg(kRegGain1), gain1_value(config)},
                        {wreg(kRegGain2), gain2_value(config)},
                        {kCmdNull, 0}};
  const std::uint16_t expected_ack[] = {0, 0, wreg_ack(kRegMode), wreg_ack(kRegClock), wreg_ack(kRegGain1), wreg_ack(kRegGain2)};
  std::uint8_t rx[kFrameBytes];
  for (std::size_t i = 0; i < sizeof(steps) / sizeof(steps[0]); ++i) {
    const Status s = exchange(steps[i].command, steps[i].data, rx);
    if (s != Status::kOk) return s;
    const std::uint16_t response = frame_word16(rx, 0);
    if (i == 1) {
      device_id_ = response;
      if ((response & 0xFF00u) != 0x2600u) return Status::kNotSupported;
    } else if (i >= 2 && response != expected_ack[i]) {
      return Status::kIoError;
    }
  }
  consumed_edges_ = drdy_edges_;
  return Status::kOk;
}

Result<std::uint16_t> Ads131m06::read_register(std::uint8_t address) {
  if (address > 0x3F) return Status::kInvalidArgument;
  std::uint8_t rx[kFrameBytes];
  Status s = exchange(rreg(address), 0, rx);
  if (s != Status::kOk) return s;
  s = exchange(kCmdNull, 0, rx);
  if (s != Status::kOk) return s;
  return frame_word16(rx, 0);
}

Status Ads131m06::write_register(std::uint8_t address, std::uint16_t value) {
  if (address > 0x3F) return Status::kInvalidArgument;
  std::uint8_t rx[kFrameBytes];
  Status s = exchange(wreg(address), value, rx);
  if (s != Status::kOk) return s;
  s = exchange(kCmdNull, 0, rx);
  if (s != Status::kOk) return s;
  return frame_word16(rx, 0) == wreg_ack(address) ? Status::kOk : Status::kIoError;
}

Status Ads131m06::read_sample(RawGaugeSample& out) {
  const std::uint32_t edges = drdy_edges_;
  if (edges == consumed_edges_) return Status::kEmpty;
  const std::uint32_t pending = edges - consumed_edges_;
  consumed_edges_ = edges;
  if (pending > 1) counters_.missed_frames += pending - 1;
  std::uint8_t rx[kFrameBytes];
  const Status s = exchange(kCmdNull, 0, rx);
  if (s != Status::kOk) return s;
  const std::uint16_t status = frame_word16(rx, 0);
  if ((status & kStatusDrdyMask) == 0) {
    ++counters_.stale_frames;
    return Status::kEmpty;
  }
  out = RawGaugeSample{};
  for (int c = 0; c < kChannels; ++c) out.counts[c] = frame_channel(rx, c);
  out.channels = kChannels;
  out.device_status = status;
  out.sequence = edges;
  out.timestamp_us = clock_.now_us();
  return Status::kOk;
}

}  // namespace ftskill::ads131m06
