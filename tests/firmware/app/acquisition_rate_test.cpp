// The F/T task runs at the application's acquisition rate (FTSKILL_FT_RATE_HZ: 1 kHz
// default, up to 8 kHz), and the pipeline filters at that rate. Built twice: test_app (the
// default) and test_app_8k (the top rate).
#include <cstdint>

#include "app/application.hpp"
#include "doubles/can_bus_spy.hpp"
#include "doubles/fake_clock.hpp"
#include "doubles/flash_storage_fake.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {
struct NullConsole final : SerialPort {
  std::size_t write(const std::uint8_t*, std::size_t len) override { return len; }
  std::size_t read(std::uint8_t*, std::size_t) override { return 0; }
};
// A sample every acquisition period, zero load.
struct RateFrontEnd final : FtFrontEnd {
  explicit RateFrontEnd(const Clock& c) : clock(c) {}
  bool data_ready() const override { return clock.now_us() >= next_us; }
  Status read(RawGaugeSample& out) override {
    if (!data_ready()) return Status::kEmpty;
    out = RawGaugeSample{};
    out.timestamp_us = clock.now_us();
    out.channels = 6;
    out.sequence = sequence++;
    next_us += Application::kFtPeriodUs;
    return Status::kOk;
  }
  const Clock& clock;
  std::uint64_t next_us = 0;
  std::uint32_t sequence = 0;
};
}  // namespace

TEST_GROUP(AcquisitionRate){};

TEST(AcquisitionRate, FtTaskRunsAtTheConfiguredRateAndTakesEverySample) {
  test::FakeClock clock;
  NullConsole console;
  test::CanBusSpy bus;
  RateFrontEnd front_end(clock);
  test::FlashStorageFake storage(4, 16 * 1024, 4);
  ApplicationConfig config;
  config.report_to_console = false;
  Application app(clock, console, nullptr, bus, front_end, storage, config);
  while (clock.now_us() < 1000000) {
    if (!app.step()) clock.set_us(app.next_release_us());
  }
  STRCMP_EQUAL("ft", app.scheduler().config(1).name);
  CHECK_EQUAL(Application::kFtPeriodUs, app.scheduler().config(1).period_us);
  CHECK_EQUAL(Application::kFtRateHz, app.scheduler().status(1).runs);
  CHECK_EQUAL(0u, app.scheduler().status(1).skipped);
  CHECK_EQUAL(static_cast<float>(Application::kFtRateHz), app.acquisition().pipeline().config().filter.sample_rate_hz);
  CHECK_TRUE(app.acquisition().counters().samples >= Application::kFtRateHz - 1);
  CHECK_EQUAL(0u, app.acquisition().counters().lost_samples);
}
