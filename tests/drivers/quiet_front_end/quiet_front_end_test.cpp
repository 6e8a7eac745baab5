// tests/drivers/quiet_front_end: one zero-load sample a millisecond of the clock.
#include "CppUTest/TestHarness.h"
#include "doubles/fake_clock.hpp"
#include "quiet_front_end/quiet_front_end.hpp"

using namespace ftskill;

TEST_GROUP(QuietFrontEnd) {
  test::FakeClock clock{0};
  quiet::QuietFrontEnd front_end{clock};
};

TEST(QuietFrontEnd, FirstSampleIsReadyAtOnceWithSixZeroChannels) {
  clock.set_us(250);
  CHECK_TRUE(front_end.data_ready());
  RawGaugeSample s;
  s.counts[0] = 7;
  CHECK_TRUE(front_end.read(s) == Status::kOk);
  CHECK_EQUAL(6u, s.channels);
  CHECK_EQUAL(0, s.counts[0]);
  CHECK_EQUAL(0u, s.sequence);
  CHECK_EQUAL(0u, s.device_status);
  CHECK_EQUAL(250u, s.timestamp_us);
}

TEST(QuietFrontEnd, NextSampleComesAtTheNextWholeMillisecond) {
  clock.set_us(250);
  RawGaugeSample s;
  CHECK_TRUE(front_end.read(s) == Status::kOk);
  clock.set_us(999);
  CHECK_FALSE(front_end.data_ready());
  s.sequence = 77;
  CHECK_TRUE(front_end.read(s) == Status::kEmpty);
  CHECK_EQUAL(77u, s.sequence);  // unchanged
  clock.set_us(1000);
  CHECK_TRUE(front_end.read(s) == Status::kOk);
  CHECK_EQUAL(1u, s.sequence);
  CHECK_EQUAL(1000u, s.timestamp_us);
}

TEST(QuietFrontEnd, LateReadSkipsTheMissedMillisecondsWithoutABurst) {
  RawGaugeSample s;
  CHECK_TRUE(front_end.read(s) == Status::kOk);
  clock.set_us(5300);
  CHECK_TRUE(front_end.read(s) == Status::kOk);
  CHECK_EQUAL(1u, s.sequence);
  CHECK_FALSE(front_end.data_ready());
  clock.set_us(6000);
  CHECK_TRUE(front_end.data_ready());
}
