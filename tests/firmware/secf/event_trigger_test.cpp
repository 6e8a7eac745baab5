// The event trigger (event_trigger.hpp): persistence before an event, short runs dropped,
// unclassified samples keeping the previous SECF, one event a period, and the guard's forced event.
#include "secf/event_trigger.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill::secf;

namespace {
constexpr std::uint8_t kNc = static_cast<std::uint8_t>(Secf::kNoContact);
constexpr std::uint8_t kB = static_cast<std::uint8_t>(Secf::kBottom);
constexpr std::uint8_t kRs = static_cast<std::uint8_t>(Secf::kRightSide);
constexpr std::uint64_t kPeriod = 10000;  // 100 Hz
}  // namespace

TEST_GROUP(EventTrigger) {
  EventTrigger trigger{100000};
  // Feeds `secf` for `periods` periods from t; returns the number of events and the last one.
  int feed(std::uint64_t& t, std::uint8_t secf, int periods, TriggerEvent* last = nullptr) {
    int n = 0;
    for (int i = 0; i < periods; ++i, t += kPeriod) {
      const TriggerEvent e = trigger.update(t, secf);
      if (e.fired) {
        ++n;
        if (last != nullptr) *last = e;
      }
    }
    return n;
  }
};

TEST(EventTrigger, AnSecfBecomesAnEventOnlyAfterItPersistsTheConfiguredTime) {
  std::uint64_t t = 0;
  LONGS_EQUAL(0, feed(t, kNc, 10));  // 0 .. 90 ms
  TriggerEvent e;
  LONGS_EQUAL(1, feed(t, kNc, 1, &e));  // at 100 ms
  LONGS_EQUAL(kNc, e.secf);
  LONGS_EQUAL(100000, e.time_us);
  LONGS_EQUAL(0, feed(t, kNc, 50));  // no second event while it stays
}

TEST(EventTrigger, ARunShorterThanThePersistenceIsNoEvent) {
  std::uint64_t t = 0;
  feed(t, kNc, 20);
  LONGS_EQUAL(0, feed(t, kB, 9));  // 90 ms of bottom
  LONGS_EQUAL(0, feed(t, kNc, 30));
  LONGS_EQUAL(kNc, trigger.current());
}

TEST(EventTrigger, UnclassifiedSamplesKeepThePreviousSecfAndDoNotBreakItsRun) {
  std::uint64_t t = 0;
  feed(t, kNc, 20);
  feed(t, kB, 5);
  TriggerEvent e;
  LONGS_EQUAL(1, feed(t, kUnclassified, 6, &e));  // bottom persists through the unclassified samples
  LONGS_EQUAL(kB, e.secf);
  LONGS_EQUAL(0, feed(t, kUnclassified, 50));
  LONGS_EQUAL(kB, trigger.current());
}

TEST(EventTrigger, UnclassifiedBeforeAnyClassificationGivesNothing) {
  std::uint64_t t = 0;
  LONGS_EQUAL(0, feed(t, kUnclassified, 50));
  LONGS_EQUAL(kUnclassified, trigger.current());
}

TEST(EventTrigger, AtMostOneEventPerPeriodEvenWithoutPersistence) {
  trigger.set_persistence(0);
  std::uint64_t t = 0;
  // Every period a different SECF: each period gives exactly its own one event.
  LONGS_EQUAL(1, feed(t, kNc, 1));
  LONGS_EQUAL(1, feed(t, kB, 1));
  LONGS_EQUAL(1, feed(t, kRs, 1));
  LONGS_EQUAL(kRs, trigger.current());
}

TEST(EventTrigger, TheGuardMakesThePersistingSecfAnEventAtOnce) {
  std::uint64_t t = 0;
  feed(t, kNc, 20);
  feed(t, kB, 3);
  const TriggerEvent e = trigger.force(t);
  CHECK(e.fired);
  CHECK(e.by_guard);
  LONGS_EQUAL(kB, e.secf);
  CHECK_FALSE(trigger.force(t).fired);  // already the current SECF
}
