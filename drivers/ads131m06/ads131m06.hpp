// drivers/ads131m06/ads131m06.hpp — TI ADS131M06 six-channel 24-bit delta-sigma ADC on SPI, as
// the board's FtFrontEnd (one strain-gauge bridge per channel).
//
// Wire format (TI datasheet SBAS949A; docs/datasheet-facts.md, "ADS131M06 wire format"): SPI mode 1, frames of 8 words
// of 24 bits (MODE.WLENGTH = 01, the default). DIN: command word, 7 zero words (input CRC off).
// DOUT: the response to the previous frame's command (STATUS after NULL), CH0..CH5 (24-bit two's
// complement), then the output CRC: CRC-16-CCITT (poly 0x1021, seed 0xFFFF, MSB first;
// core/crc.hpp crc16_ccitt) over the 21 bytes before it, in the top 16 bits of word 7.
// Commands and registers are 16 bits, MSB-aligned in a word (the low byte of the word is 0).
//
// Integration: the composition root owns the SpiBus (CS per device), the Clock and one Ads131m06;
// the DRDY falling-edge interrupt calls notify_data_ready(); the acquisition task (firmware/ft
// FtAcquisition) polls data_ready() / read(). init() once after power-up (or after a reset).
// Thread model: notify_data_ready() may run in an ISR; everything else in one thread. The edge
// counter is a 32-bit word the ISR only increments (a single aligned store on Cortex-M).
//
// read():
//   kEmpty      no DRDY edge since the last read (no bus traffic), or the frame's STATUS shows no
//               new conversion (DRDY bits clear; counted as stale_frames)
//   kCrcError   the frame failed its CRC (dropped, counted)
//   kTimeout    the frame is all 0x00 or all 0xFF: nobody drives DOUT (counted as no_response)
//   kIoError    the bus failed (SpiBus status passed on as kIoError, counted)
//   kOk         counts[0..5] sign-extended, channels = 6, device_status = STATUS, sequence = the
//               number of DRDY edges seen (so a gap means conversions were overwritten unread;
//               counted as missed_frames), timestamp_us = clock at the read.
// Cost: read() is one 24-byte transfer plus a 21-byte CRC; init() six 24-byte transfers. No heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/spi_bus.hpp"
#include "platform/status.hpp"

namespace ftskill::ads131m06 {

constexpr std::size_t kWordBytes = 3;
constexpr std::size_t kFrameWords = 8;
constexpr std::size_t kFrameBytes = kWordBytes * kFrameWords;  // 24
constexpr int kChannels = 6;

// Commands (16-bit opcodes).
constexpr std::uint16_t kCmdNull = 0x0000;
constexpr std::uint16_t kCmdReset = 0x0011;
constexpr std::uint16_t kCmdStandby = 0x0022;
constexpr std::uint16_t kCmdWakeup = 0x0033;
constexpr std::uint16_t kCmdLock = 0x0555;
constexpr std::uint16_t kCmdUnlock = 0x0655;
// RREG 101a aaaa annn nnnn, WREG 011a aaaa annn nnnn (6-bit address, count - 1).
constexpr std::uint16_t rreg(std::uint8_t address, std::uint8_t count = 1) {
  return static_cast<std::uint16_t>(0xA000u | ((address & 0x3Fu) << 7) | ((count - 1u) & 0x7Fu));
}
constexpr std::uint16_t wreg(std::uint8_t address, std::uint8_t count = 1) {
  return static_cast<std::uint16_t>(0x6000u | ((address & 0x3Fu) << 7) | ((count - 1u) & 0x7Fu));
}
// The device acknowledges WREG with 010a aaaa ammm mmmm in the next frame.
constexpr std::uint16_t wreg_ack(std::uint8_t address, std::uint8_t count = 1) {
  return static_cast<std::uint16_t>(0x4000u | ((address & 0x3Fu) << 7) | ((count - 1u) & 0x7Fu));
}

// Registers.
constexpr std::uint8_t kRegId = 0x00;      // 26xxh
constexpr std::uint8_t kRegStatus = 0x01;
constexpr std::uint8_t kRegMode = 0x02;
constexpr std::uint8_t kRegClock = 0x03;
constexpr std::uint8_t kRegGain1 = 0x04;   // PGAGAIN0..3 at bits 2:0, 6:4, 10:8, 14:12
constexpr std::uint8_t kRegGain2 = 0x05;   // PGAGAIN4..5 at bits 2:0, 6:4

// STATUS bits.
constexpr std::uint16_t kStatusCrcErr = 1u << 12;  // the last input frame failed its CRC
constexpr std::uint16_t kStatusReset = 1u << 10;   // the device was reset since MODE.RESET was cleared
constexpr std::uint16_t kStatusDrdyMask = 0x003F;  // DRDY5..0: new data on channel n

enum class Osr : std::uint8_t { k128 = 0, k256, k512, k1024, k2048, k4096, k8192 };

struct Config {
  Osr osr = Osr::k1024;                              // f_DATA = f_CLKIN / (2 OSR): 4 kSPS at 8.192 MHz
  std::uint8_t gain_code[kChannels] = {0, 0, 0, 0, 0, 0};  // 0..7: gain 1, 2, 4 ... 128
};

// Register values init() writes for a configuration (also what the tests check against).
constexpr std::uint16_t mode_value() {
  // RESET flag cleared, WLENGTH = 01 (24 bit), CRC_TYPE = 0 (CCITT), TIMEOUT on, DRDY on the most
  // lagging channel, active-low level (DRDY_FMT = 0).
  return 0x0110;
}
constexpr std::uint16_t clock_value(Osr osr) {
  return static_cast<std::uint16_t>(0x3F00u | (static_cast<unsigned>(osr) << 2) | 0x2u);  // all channels, high resolution
}
std::uint16_t gain1_value(const Config& c);
std::uint16_t gain2_value(const Config& c);

struct Counters {
  std::uint32_t frames = 0;        // frames transferred by read()
  std::uint32_t crc_errors = 0;
  std::uint32_t no_response = 0;
  std::uint32_t bus_errors = 0;
  std::uint32_t stale_frames = 0;
  std::uint32_t missed_frames = 0;  // DRDY edges that were not read before the next one
};

class Ads131m06 final : public FtFrontEnd {
 public:
  Ads131m06(SpiBus& spi, const Clock& clock) : spi_(spi), clock_(clock) {}
  Ads131m06(const Ads131m06&) = delete;
  Ads131m06& operator=(const Ads131m06&) = delete;

  // Check the ID (26xxh, else kNotSupported), write MODE, CLOCK, GAIN1, GAIN2 and check each
  // acknowledgement (kIoError on a wrong one). kCrcError / kTimeout / kIoError as for read().
  // Clears the DRDY edge count. Bounded: six frames.
  [[nodiscard]] Status init(const Config& config);
  // One register by RREG (two frames: the command, then a NULL that brings the value back).
  // Conversions read during these frames are dropped. Errors as for read().
  [[nodiscard]] Result<std::uint16_t> read_register(std::uint8_t address);
  // One register by WREG, checked against the device's acknowledgement (kIoError otherwise).
  [[nodiscard]] Status write_register(std::uint8_t address, std::uint16_t value);
  // From the DRDY interrupt. O(1).
  void notify_data_ready() { drdy_edges_ = drdy_edges_ + 1u; }

  bool data_ready() const override { return drdy_edges_ != consumed_edges_; }
  // Inline on purpose: a class without an out-of-line virtual has its vtable (and, in RTTI
  // builds such as the sanitizer tests, its typeinfo) emitted where it is used.
  Status read(RawGaugeSample& out) override { return read_sample(out); }

  const Counters& counters() const { return counters_; }
  std::uint16_t device_id() const { return device_id_; }

 private:
  Status read_sample(RawGaugeSample& out);
  // One frame: command word (plus up to one data word) out, the 24-byte response in.
  Status exchange(std::uint16_t command, std::uint16_t data, std::uint8_t (&rx)[kFrameBytes]);

  SpiBus& spi_;
  const Clock& clock_;
  volatile std::uint32_t drdy_edges_ = 0;
  std::uint32_t consumed_edges_ = 0;
  std::uint16_t device_id_ = 0;
  Counters counters_{};
};

// Frame helpers, public for tests and tools.
inline std::uint16_t frame_word16(const std::uint8_t* frame, std::size_t word) {
  return static_cast<std::uint16_t>((frame[word * kWordBytes] << 8) | frame[word * kWordBytes + 1]);
}
inline std::int32_t frame_channel(const std::uint8_t* frame, int channel) {
  const std::uint8_t* p = frame + (1 + static_cast<std::size_t>(channel)) * kWordBytes;
  const std::uint32_t raw = (static_cast<std::uint32_t>(p[0]) << 16) | (static_cast<std::uint32_t>(p[1]) << 8) | p[2];
  return static_cast<std::int32_t>(raw ^ 0x800000u) - 0x800000;  // sign-extend 24 bits
}

}  // namespace ftskill::ads131m06
