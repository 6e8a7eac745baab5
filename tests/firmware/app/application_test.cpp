// firmware/app: the task table both ports run, and its console report.
#include <string>

#include "app/application.hpp"
#include "doubles/fake_clock.hpp"

#include "CppUTest/TestHarness.h"

namespace {
struct ConsoleCapture final : ftskill::SerialPort {
  std::size_t write(const std::uint8_t* data, std::size_t len) override {
    text.append(reinterpret_cast<const char*>(data), len);
    return len;
  }
  std::size_t read(std::uint8_t*, std::size_t) override { return 0; }
  std::string text;
};
}  // namespace

TEST_GROUP(Application){};

TEST(Application, RunsItsTasksAtTheirPeriodsAndReportsCounters) {
  ftskill::test::FakeClock clock;
  ConsoleCapture console;
  ftskill::Application app(clock, console, nullptr, false);
  while (clock.now_us() < 1000000) {
    if (!app.step()) clock.set_us(app.next_release_us());
  }
  CHECK_EQUAL(1000u, app.scheduler().status(0).runs);
  CHECK_EQUAL(10u, app.heartbeats());
  CHECK_TRUE(console.text.empty());  // periodic report off

  app.write_report();
  CHECK_TRUE(console.text.find("task safety runs=1000 overruns=0 skipped=0") != std::string::npos);
  CHECK_TRUE(console.text.find("task heartbeat runs=10 ") != std::string::npos);
  CHECK_TRUE(console.text.find("uptime_ms=1000 ") != std::string::npos);
}

TEST(Application, SafetyTaskIsTheMostUrgent) {
  for (std::size_t i = 1; i < ftskill::Application::kTaskCount; ++i) {
    CHECK_TRUE(ftskill::Application::kTaskSpecs[i].priority > ftskill::Application::kTaskSpecs[0].priority);
  }
  STRCMP_EQUAL("safety", ftskill::Application::kTaskSpecs[0].name);
}
