// firmware/som: the contact-state monitor — what it judges, its veto, its unknown state and stop,
// its reports, and which map images it takes.
#include <string>

#include "board_map.hpp"
#include "som/som_monitor.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::som;

namespace {

constexpr float kBoardFullScale[6] = {40.0f, 40.0f, 40.0f, 2.0f, 2.0f, 2.0f};
// Two contact states: pressing down 10 N, and pressing down with 5 N sideways and a moment.
constexpr double kStateA[6] = {0, 0, -10000, 0, 0, 0};
constexpr double kStateB[6] = {5000, 0, -10000, 0, 300, 0};

Percept percept(const double w[6]) {
  Percept p;
  for (int k = 0; k < 3; ++k) p.force_mN[k] = static_cast<std::int32_t>(w[k]);
  for (int k = 0; k < 3; ++k) p.moment_mNm[k] = static_cast<std::int32_t>(w[3 + k]);
  for (int k = 0; k < 6; ++k) {
    p.pattern.v[k] = uncentred(test::component_of(w[k], kBoardFullScale[k]));
  }
  return p;
}

}  // namespace

TEST_GROUP(ContactStateMonitor) {
  MonitorSettings settings;
  std::vector<std::uint8_t> image;
  void setup() override {
    settings.unknown_samples = 3;
    settings.report_every = 5;
    image = test::two_state_map(kStateA, kStateB, kBoardFullScale, 800);  // mu: 800 LSB, 2 N on a 40 N scale
  }
};

TEST(ContactStateMonitor, WithoutAMapItJudgesNothing) {
  ContactStateMonitor m(settings);
  CHECK_FALSE(m.running());
  const MonitorVerdict v = m.on_percept(percept(kStateB));
  CHECK_FALSE(v.veto_learning);
  CHECK_TRUE(v.stop == Fault::kNone);
  MonitorReport r;
  CHECK_FALSE(m.take_report(r));
  CHECK_EQUAL(0u, m.counters().samples);
}

TEST(ContactStateMonitor, NamesTheStateOfEverySampleInContactAndReportsAtItsRate) {
  ContactStateMonitor m(settings);
  CHECK_TRUE(m.check_map_image(image.data(), image.size(), kBoardFullScale).ok());
  CHECK_TRUE(m.load_map_image(image.data(), image.size()) == ImageRefusal::kNone);
  CHECK_TRUE(m.running());
  for (int i = 0; i < 5; ++i) CHECK_FALSE(m.on_percept(percept(kStateB)).veto_learning);
  MonitorReport r;
  CHECK_TRUE(m.take_report(r));
  CHECK_EQUAL(1u, r.unit);   // column 1, row 0
  CHECK_EQUAL(1u, r.state);  // label b
  CHECK_TRUE(r.distance < 10);
  CHECK_EQUAL(kFlagInContact, r.flags);
  CHECK_FALSE(m.take_report(r));  // one a report_every samples
  CHECK_EQUAL(5u, m.counters().samples);
  CHECK_EQUAL(0u, m.counters().unknown_samples);
}

TEST(ContactStateMonitor, AnUnknownSampleIsVetoedAndARunOfThemIsAnUnknownStateThatStopsOnce) {
  settings.stop_on_unknown = true;
  ContactStateMonitor m(settings);
  CHECK_TRUE(m.load_map_image(image.data(), image.size()) == ImageRefusal::kNone);
  const double far[6] = {-15000, 8000, -12000, 500, -400, 100};  // neither state
  MonitorVerdict v = m.on_percept(percept(far));
  CHECK_TRUE(v.veto_learning);
  CHECK_TRUE(v.stop == Fault::kNone);
  CHECK_FALSE(m.unknown_state());
  v = m.on_percept(percept(far));
  v = m.on_percept(percept(far));  // the third in a row
  CHECK_TRUE(m.unknown_state());
  CHECK_TRUE(v.stop == Fault::kMonitorUnknownState);
  MonitorReport r;
  CHECK_TRUE(m.take_report(r));  // at once when the unknown state begins
  CHECK_EQUAL(kFlagInContact | kFlagUnknownSample | kFlagUnknownState | kFlagStopAsked, r.flags);
  CHECK_TRUE(m.on_percept(percept(far)).stop == Fault::kNone);  // one stop an unknown state
  CHECK_TRUE(m.on_percept(percept(kStateA)).stop == Fault::kNone);
  CHECK_FALSE(m.unknown_state());  // one known sample ends it
  CHECK_EQUAL(1u, m.counters().unknown_states);
  CHECK_EQUAL(1u, m.counters().stops);
  CHECK_EQUAL(4u, m.counters().unknown_samples);
}

TEST(ContactStateMonitor, OutOfContactNothingIsJudgedAndReportOnlyNeverStops) {
  ContactStateMonitor m(settings);  // stop_on_unknown false: report only
  CHECK_TRUE(m.load_map_image(image.data(), image.size()) == ImageRefusal::kNone);
  const double free_space[6] = {100, -50, 200, 0, 0, 0};  // 0.23 N: not a contact
  for (int i = 0; i < 10; ++i) CHECK_FALSE(m.on_percept(percept(free_space)).veto_learning);
  CHECK_EQUAL(0u, m.counters().samples);
  const double far[6] = {-15000, 8000, -12000, 500, -400, 100};
  for (int i = 0; i < 10; ++i) CHECK_TRUE(m.on_percept(percept(far)).stop == Fault::kNone);
  CHECK_TRUE(m.unknown_state());
  CHECK_EQUAL(0u, m.counters().stops);
  m.set_enabled(false);
  CHECK_FALSE(m.running());
  CHECK_FALSE(m.unknown_state());
}

TEST(ContactStateMonitor, TakesOnlyMapsScaledAsThisBoardScales) {
  ContactStateMonitor m(settings);
  const float other[6] = {20.0f, 40.0f, 40.0f, 2.0f, 2.0f, 2.0f};
  MapCheck c = m.check_map_image(image.data(), image.size(), other);
  CHECK_TRUE(c.fit == MapFit::kFullScaleMismatch);
  CHECK_EQUAL(0, c.axis);
  const std::vector<std::uint8_t> zscore = test::two_state_map(kStateA, kStateB, kBoardFullScale, 800, Scaling::kZScore);
  CHECK_TRUE(m.check_map_image(zscore.data(), zscore.size(), kBoardFullScale).fit == MapFit::kScaling);
  const std::vector<std::uint8_t> seven = test::two_state_map(kStateA, kStateB, kBoardFullScale, 800, Scaling::kFullScales, 7);
  CHECK_TRUE(m.check_map_image(seven.data(), seven.size(), kBoardFullScale).fit == MapFit::kInputs);
  std::vector<std::uint8_t> corrupt = image;
  corrupt[60] ^= 0x40;
  c = m.check_map_image(corrupt.data(), corrupt.size(), kBoardFullScale);
  CHECK_TRUE(c.fit == MapFit::kImage);
  CHECK_TRUE(c.image == ImageRefusal::kCrc);
  CHECK_FALSE(m.has_map());  // checking changes nothing
}

TEST(ContactStateMonitor, ItsFlagsAreTheFramesFlags) {
  std::string line;
  ContactStateMonitor m(settings);
  char buffer[160];
  TextWriter w(buffer, sizeof buffer);
  CHECK_TRUE(m.write_report_line(0, w));
  STRCMP_CONTAINS("som map=none running=0", w.c_str());
  CHECK_FALSE(m.write_report_line(1, w));
}

// The regions' timing windows: "b" may be active 0-50 ms after first contact, "a" is required by
// 30 ms. One sample a millisecond.
TEST(ContactStateMonitor, ARegionOutOfItsWindowOrSkippedRaisesTheTimingAlarmUntilTheContactEnds) {
  const RegionWindow windows[2] = {RegionWindow{0, 30, kWindowHolds | kWindowRequired}, RegionWindow{0, 50, kWindowHolds}};
  const auto timed = test::two_state_map(kStateA, kStateB, kBoardFullScale, 800, Scaling::kFullScales, 6, windows);
  settings.report_every = 1000;  // only the reports an alarm forces
  ContactStateMonitor m(settings);
  CHECK_TRUE(m.load_map_image(timed.data(), timed.size()) == ImageRefusal::kNone);
  std::uint64_t t_us = 1000000;
  const auto at = [&](const double w[6]) {
    Percept p = percept(w);
    p.time_us = t_us;
    t_us += 1000;
    return m.on_percept(p);
  };
  // A normal contact: a first, then b within its window.
  for (int i = 0; i < 20; ++i) at(kStateA);
  for (int i = 0; i < 20; ++i) at(kStateB);
  MonitorReport r;
  CHECK_FALSE(m.take_report(r));
  CHECK_EQUAL(0u, m.counters().timing_alarms);
  // The contact ends: 100 ms of free space.
  const double free_space[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 120; ++i) at(free_space);
  // A contact that stays in b: "a" is skipped at 31 ms, "b" runs past 50 ms.
  for (int i = 0; i < 31; ++i) at(kStateB);
  CHECK_FALSE(m.take_report(r));
  CHECK_TRUE(at(kStateB).stop == Fault::kNone);  // 31 ms: a skipped; reported at once, no stop
  CHECK_EQUAL(1u, m.timing().counters().skipped);
  CHECK_TRUE(m.take_report(r));
  CHECK_TRUE((r.flags & kFlagTimingAlarm) != 0);
  for (int i = 0; i < 19; ++i) at(kStateB);  // 32-50 ms
  CHECK_FALSE(m.take_report(r));
  at(kStateB);  // 51 ms: b outside its window
  CHECK_TRUE(m.take_report(r));
  CHECK_TRUE((r.flags & kFlagTimingAlarm) != 0);
  CHECK_EQUAL(2u, m.counters().timing_alarms);
  CHECK_EQUAL(1u, m.timing().counters().skipped);
  CHECK_EQUAL(1u, m.timing().counters().outside);
  // The next contact starts clean.
  for (int i = 0; i < 120; ++i) at(free_space);
  for (int i = 0; i < 10; ++i) at(kStateA);
  char buffer[200];
  TextWriter w(buffer, sizeof buffer);
  CHECK_TRUE(m.write_report_line(0, w));
  STRCMP_CONTAINS("timing_outside=1 timing_skipped=1", w.c_str());
}
