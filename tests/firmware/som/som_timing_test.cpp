// firmware/som: the regions' timing windows (som_timing.hpp) — an alarm for a region active
// outside its window and for a required region skipped, each once per region and contact.
#include "som/som_timing.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill::som;

TEST_GROUP(TimingWatch) {
  // Region 0: 0-100 ms, required (the start zone); region 1: 50-300 ms; region 2: no window.
  RegionWindow windows[3] = {RegionWindow{0, 100, kWindowHolds | kWindowRequired}, RegionWindow{50, 300, kWindowHolds},
                             RegionWindow{}};
  TimingWatch watch;
  void setup() override {
    watch.set_windows(windows, 3);
    watch.begin_contact();
  }
};

TEST(TimingWatch, ANormalContactRaisesNothing) {
  CHECK_TRUE(watch.has_windows());
  for (std::uint32_t t = 0; t <= 100; t += 10) CHECK_EQUAL(0, watch.on_sample(t, 0));
  for (std::uint32_t t = 110; t <= 300; t += 10) CHECK_EQUAL(0, watch.on_sample(t, 1));
  CHECK_EQUAL(0, watch.on_sample(500, 2));           // no window: any time
  CHECK_EQUAL(0, watch.on_sample(600, kUnlabelled));  // unknown or unlabelled: nothing
  CHECK_EQUAL(0, watch.end_contact());
  CHECK_FALSE(watch.alarmed());
  CHECK_EQUAL(0u, watch.counters().outside + watch.counters().skipped);
}

TEST(TimingWatch, ARegionOutsideItsWindowAlarmsOncePerContact) {
  CHECK_EQUAL(0, watch.on_sample(0, 0));
  CHECK_EQUAL(kTimingOutside, watch.on_sample(20, 1));  // before its earliest 50 ms
  CHECK_EQUAL(0, watch.on_sample(30, 1));               // the same region again: already raised
  CHECK_TRUE(watch.alarmed());
  CHECK_EQUAL(kTimingOutside, watch.on_sample(150, 0));  // region 0 after its latest
  CHECK_EQUAL(2u, watch.counters().outside);
  watch.begin_contact();  // a new contact: nothing raised yet
  CHECK_FALSE(watch.alarmed());
  CHECK_EQUAL(kTimingOutside | kTimingSkipped, watch.on_sample(400, 1));  // and region 0 never came
  CHECK_EQUAL(3u, watch.counters().outside);
}

TEST(TimingWatch, ARequiredRegionNotVisitedByItsLatestTimeIsSkipped) {
  CHECK_EQUAL(0, watch.on_sample(60, 1));
  CHECK_EQUAL(0, watch.on_sample(100, 1));                // region 0's latest: still time
  CHECK_EQUAL(kTimingSkipped, watch.on_sample(101, 1));   // past it, never visited
  CHECK_EQUAL(0, watch.on_sample(120, 1));                // once
  CHECK_EQUAL(0, watch.end_contact());                    // already reported
  CHECK_EQUAL(1u, watch.counters().skipped);
}

TEST(TimingWatch, AContactThatEndsBeforeARequiredRegionSkippedIt) {
  CHECK_EQUAL(0, watch.on_sample(60, 1));  // only region 1, ends at 60 ms
  CHECK_EQUAL(kTimingSkipped, watch.end_contact());
  CHECK_TRUE(watch.alarmed());
  CHECK_EQUAL(1u, watch.counters().skipped);
}

TEST(TimingWatch, WithoutWindowsNothingIsEverRaised) {
  RegionWindow none[2] = {};
  watch.set_windows(none, 2);
  CHECK_FALSE(watch.has_windows());
  watch.begin_contact();
  CHECK_EQUAL(0, watch.on_sample(100000, 0));
  CHECK_EQUAL(0, watch.end_contact());
}
