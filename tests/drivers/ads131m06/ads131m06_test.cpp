// drivers/ads131m06 against a scripted SPI bus (tests/doubles/mock_spi_bus.hpp): frame layout,
// register configuration, CRC, missing frames, and the driver feeding FtAcquisition.
#include <array>
#include <cstdint>
#include <deque>

#include "ads131m06/ads131m06.hpp"
#include "doubles/fake_clock.hpp"
#include "doubles/mock_spi_bus.hpp"
#include "ft/acquisition.hpp"

#include "CppUTest/TestHarness.h"
#include "CppUTestExt/MockSupport.h"

using namespace ftskill;
using namespace ftskill::ads131m06;
using Frame = std::array<std::uint8_t, kFrameBytes>;

namespace {

// Independent oracle: bit-by-bit CRC-16-CCITT, poly 0x1021, seed 0xFFFF, MSB first, no XOR.
std::uint16_t crc_bitwise(const std::uint8_t* d, std::size_t n) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= static_cast<std::uint16_t>(d[i] << 8);
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

// What the driver must clock out: a command word and an optional data word.
Frame command_frame(std::uint16_t cmd, std::uint16_t data = 0) {
  Frame f{};
  f[0] = static_cast<std::uint8_t>(cmd >> 8);
  f[1] = static_cast<std::uint8_t>(cmd);
  f[3] = static_cast<std::uint8_t>(data >> 8);
  f[4] = static_cast<std::uint8_t>(data);
  return f;
}

// What the device answers: a response word, six 24-bit channels, a valid CRC.
Frame device_frame(std::uint16_t response, const std::int32_t (&ch)[6] = {0, 0, 0, 0, 0, 0}) {
  Frame f{};
  f[0] = static_cast<std::uint8_t>(response >> 8);
  f[1] = static_cast<std::uint8_t>(response);
  for (int c = 0; c < 6; ++c) {
    const std::uint32_t v = static_cast<std::uint32_t>(ch[c]) & 0xFFFFFFu;
    f[3 + 3 * c] = static_cast<std::uint8_t>(v >> 16);
    f[4 + 3 * c] = static_cast<std::uint8_t>(v >> 8);
    f[5 + 3 * c] = static_cast<std::uint8_t>(v);
  }
  const std::uint16_t crc = crc_bitwise(f.data(), 21);
  f[21] = static_cast<std::uint8_t>(crc >> 8);
  f[22] = static_cast<std::uint8_t>(crc);
  return f;
}

constexpr std::uint16_t kStatusAllReady = 0x0500 | 0x003F;  // WLENGTH 24 bit, RESET, DRDY5..0

}  // namespace

TEST_GROUP(Ads131m06) {
  test::MockSpiBus spi;
  test::FakeClock clock{1000};
  Ads131m06 adc{spi, clock};
  std::deque<Frame> keep;  // the mock reads the buffers at call time: keep them alive

  void expect(const Frame& tx, const Frame& rx, Status result = Status::kOk) {
    keep.push_back(tx);
    const Frame& t = keep.back();
    keep.push_back(rx);
    const Frame& r = keep.back();
    mock("spi").expectOneCall("transfer")
        .withMemoryBufferParameter("tx", t.data(), kFrameBytes)
        .withOutputParameterReturning("rx", r.data(), kFrameBytes)
        .andReturnValue(static_cast<int>(result));
  }
  void expect_init(std::uint16_t id, const Config& cfg) {
    expect(command_frame(rreg(kRegId)), device_frame(kStatusAllReady));
    expect(command_frame(wreg(kRegMode), mode_value()), device_frame(id));
    expect(command_frame(wreg(kRegClock), clock_value(cfg.osr)), device_frame(wreg_ack(kRegMode)));
    expect(command_frame(wreg(kRegGain1), gain1_value(cfg)), device_frame(wreg_ack(kRegClock)));
    expect(command_frame(wreg(kRegGain2), gain2_value(cfg)), device_frame(wreg_ack(kRegGain1)));
    expect(command_frame(kCmdNull), device_frame(wreg_ack(kRegGain2)));
  }
  void teardown() override {
    mock("spi").checkExpectations();
    mock().clear();
  }
};

TEST(Ads131m06, CommandEncodingFollowsTheDatasheet) {
  CHECK_EQUAL(0xA000, rreg(kRegId));
  CHECK_EQUAL(0xA080, rreg(kRegStatus));
  CHECK_EQUAL(0x6100, wreg(kRegMode));
  CHECK_EQUAL(0x6182, wreg(kRegClock, 3));
  CHECK_EQUAL(0x4100, wreg_ack(kRegMode));
  CHECK_EQUAL(0x3F0E, clock_value(Osr::k1024));  // the datasheet's documented default fields
  Config c;
  c.gain_code[0] = 1;
  c.gain_code[3] = 7;
  c.gain_code[5] = 2;
  CHECK_EQUAL(0x7001, gain1_value(c));
  CHECK_EQUAL(0x0020, gain2_value(c));
}

TEST(Ads131m06, InitChecksTheIdAndWritesModeClockAndGains) {
  Config cfg;
  cfg.osr = Osr::k512;  // 8 kSPS at 8.192 MHz
  cfg.gain_code[2] = 4;
  expect_init(0x2621, cfg);
  CHECK_TRUE(adc.init(cfg) == Status::kOk);
  CHECK_EQUAL(0x2621, adc.device_id());
}

TEST(Ads131m06, InitRefusesAnotherDevice) {
  Config cfg;
  expect(command_frame(rreg(kRegId)), device_frame(kStatusAllReady));
  expect(command_frame(wreg(kRegMode), mode_value()), device_frame(0x2401));  // an ADS131M04
  CHECK_TRUE(adc.init(cfg) == Status::kNotSupported);
}

TEST(Ads131m06, InitFailsWhenAWriteIsNotAcknowledged) {
  Config cfg;
  expect(command_frame(rreg(kRegId)), device_frame(kStatusAllReady));
  expect(command_frame(wreg(kRegMode), mode_value()), device_frame(0x2620));
  expect(command_frame(wreg(kRegClock), clock_value(cfg.osr)), device_frame(0x0000 | kStatusAllReady));
  CHECK_TRUE(adc.init(cfg) == Status::kIoError);
}

TEST(Ads131m06, ReadWithoutDataReadyIsEmptyAndTouchesNoBus) {
  RawGaugeSample s;
  CHECK_FALSE(adc.data_ready());
  CHECK_TRUE(adc.read(s) == Status::kEmpty);
}

TEST(Ads131m06, ReadDecodesStatusAndSignExtendedChannels) {
  const std::int32_t ch[6] = {1, -1, 8388607, -8388608, 123456, -654321};
  expect(command_frame(kCmdNull), device_frame(kStatusAllReady, ch));
  clock.set_us(5555);
  adc.notify_data_ready();
  CHECK_TRUE(adc.data_ready());
  RawGaugeSample s;
  CHECK_TRUE(adc.read(s) == Status::kOk);
  CHECK_EQUAL(6, s.channels);
  for (int c = 0; c < 6; ++c) CHECK_EQUAL(ch[c], s.counts[c]);
  CHECK_EQUAL(kStatusAllReady, s.device_status);
  CHECK_EQUAL(1u, s.sequence);
  CHECK_EQUAL(5555u, s.timestamp_us);
  CHECK_FALSE(adc.data_ready());
}

TEST(Ads131m06, RejectsFrameWithCorruptCrc) {
  Frame bad = device_frame(kStatusAllReady, {10, 20, 30, 40, 50, 60});
  bad[7] ^= 0x01;  // one bit of CH1 flipped on the wire
  expect(command_frame(kCmdNull), bad);
  adc.notify_data_ready();
  RawGaugeSample s;
  s.counts[0] = -77;
  CHECK_TRUE(adc.read(s) == Status::kCrcError);
  CHECK_EQUAL(-77, s.counts[0]);  // nothing delivered
  CHECK_EQUAL(1u, adc.counters().crc_errors);
}

TEST(Ads131m06, MissedDataReadyEdgesAreCountedAndShowInTheSequence) {
  expect(command_frame(kCmdNull), device_frame(kStatusAllReady));
  expect(command_frame(kCmdNull), device_frame(kStatusAllReady));
  RawGaugeSample s;
  adc.notify_data_ready();
  CHECK_TRUE(adc.read(s) == Status::kOk);
  CHECK_EQUAL(1u, s.sequence);
  adc.notify_data_ready();
  adc.notify_data_ready();
  adc.notify_data_ready();  // two conversions overwritten before the read
  CHECK_TRUE(adc.read(s) == Status::kOk);
  CHECK_EQUAL(4u, s.sequence);
  CHECK_EQUAL(2u, adc.counters().missed_frames);
}

TEST(Ads131m06, FrameWithoutNewConversionIsEmpty) {
  expect(command_frame(kCmdNull), device_frame(0x0500));  // DRDY bits clear
  adc.notify_data_ready();
  RawGaugeSample s;
  CHECK_TRUE(adc.read(s) == Status::kEmpty);
  CHECK_EQUAL(1u, adc.counters().stale_frames);
}

TEST(Ads131m06, SilentDeviceReadsAsTimeout) {
  Frame zeros{};
  Frame ones;
  ones.fill(0xFF);
  expect(command_frame(kCmdNull), zeros);
  expect(command_frame(kCmdNull), ones);
  RawGaugeSample s;
  adc.notify_data_ready();
  CHECK_TRUE(adc.read(s) == Status::kTimeout);
  adc.notify_data_ready();
  CHECK_TRUE(adc.read(s) == Status::kTimeout);
  CHECK_EQUAL(2u, adc.counters().no_response);
}

TEST(Ads131m06, BusFailureIsAnIoError) {
  expect(command_frame(kCmdNull), device_frame(kStatusAllReady), Status::kTimeout);
  adc.notify_data_ready();
  RawGaugeSample s;
  CHECK_TRUE(adc.read(s) == Status::kIoError);
  CHECK_EQUAL(1u, adc.counters().bus_errors);
}

TEST(Ads131m06, RegisterReadAndWriteUseTwoFrames) {
  expect(command_frame(rreg(kRegClock)), device_frame(kStatusAllReady));
  expect(command_frame(kCmdNull), device_frame(0x3F0E));
  const Result<std::uint16_t> r = adc.read_register(kRegClock);
  CHECK_TRUE(r.ok());
  CHECK_EQUAL(0x3F0E, r.value());
  expect(command_frame(wreg(kRegGain2), 0x0011), device_frame(kStatusAllReady));
  expect(command_frame(kCmdNull), device_frame(wreg_ack(kRegGain2)));
  CHECK_TRUE(adc.write_register(kRegGain2, 0x0011) == Status::kOk);
  CHECK_TRUE(adc.write_register(0x40, 1) == Status::kInvalidArgument);
}

TEST(Ads131m06, FeedsTheAcquisitionPipelineWithCrcFaultsCounted) {
  ft::FtPipeline pipeline;
  ft::FtConfig cfg;
  cfg.calibration = ft::diagonal_calibration(1000.0f, 100000.0f);
  cfg.tare.at_startup = false;
  cfg.health.stuck_window = 0;
  CHECK_TRUE(ok(pipeline.configure(cfg)));
  ft::FtAcquisition acq(adc, clock, pipeline);
  expect(command_frame(kCmdNull), device_frame(kStatusAllReady, {2000, 0, -5000, 0, 10000, 0}));
  Frame bad = device_frame(kStatusAllReady);
  bad[21] ^= 0xFF;
  expect(command_frame(kCmdNull), bad);
  adc.notify_data_ready();
  acq.step();
  CHECK_TRUE(acq.latest().valid);
  DOUBLES_EQUAL(2.0, acq.latest().wrench.fx, 1e-5);
  DOUBLES_EQUAL(-5.0, acq.latest().wrench.fz, 1e-5);
  DOUBLES_EQUAL(0.1, acq.latest().wrench.my, 1e-6);
  adc.notify_data_ready();
  acq.step();
  CHECK_TRUE(acq.latest().fault == ft::FtFault::kFrontEndCrc);
  CHECK_EQUAL(1u, acq.counters().crc_errors);
}
