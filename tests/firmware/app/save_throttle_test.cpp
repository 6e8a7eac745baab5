// firmware/app/save_throttle: at most one save per interval, never while moving; and over a year of
// a cell's work (one insertion a minute, 16 hours a day) on the board's flash geometry, the record
// store erases each sector few enough times for ten years within 10,000 cycles
// (docs/flash-store.md, "Wear arithmetic").
#include <cstdint>
#include <vector>

#include "app/save_throttle.hpp"
#include "nnc/nnc_strategy.hpp"
#include "persist/record_store.hpp"
#include "platform/ram_flash.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {
constexpr std::uint64_t kMinute = 60ull * 1000000u;
}  // namespace

TEST_GROUP(SaveThrottle){};

TEST(SaveThrottle, TheFirstSaveMayComeAtOnceTheNextOnlyAfterTheInterval) {
  SaveThrottle t(15 * kMinute);
  CHECK_FALSE(t.due(0, false, false));  // nothing unsaved
  CHECK_FALSE(t.due(0, true, true));    // moving
  CHECK_TRUE(t.due(0, true, false));
  t.saved(0);
  CHECK_FALSE(t.due(14 * kMinute, true, false));
  CHECK_TRUE(t.due(15 * kMinute, true, false));
  CHECK_FALSE(t.due(15 * kMinute, true, true));
}

TEST(SaveThrottle, AZeroIntervalSavesAtEveryIdleChange) {
  SaveThrottle t(0);
  t.saved(5);
  CHECK_TRUE(t.due(5, true, false));
}

TEST(SaveThrottle, AYearOfACellWearsEachSectorLessThanATenthOfItsCycles) {
  // The board's partition: sectors 10 and 11, 2 x 128 KiB (docs/board.md).
  std::vector<std::uint8_t> bytes(2 * 128 * 1024, 0xFF);
  RamFlash flash{bytes.data(), 2, 128 * 1024, 4};
  persist::RecordStore store(flash);
  CHECK_TRUE(store.mount() == Status::kEmpty);
  // The largest knowledge record (docs/flash-store.md): a full KB and a full network. The
  // arithmetic's figure must cover what the strategy really writes.
  constexpr std::size_t kKnowledge = 8738;
  {
    nnc::NncStrategy nnc{nnc::NncConfig{}};
    nnc.boot(false);
    persist::RecordStore probe(flash);
    (void)probe.mount();
    CHECK_TRUE(ok(probe.save(nnc.kind(), nnc.layout(), [&](persist::RecordWriter& w) { return nnc.write_record(w); })));
    CHECK_TRUE(probe.info(nnc.kind()).value().length <= kKnowledge);
    std::fill(bytes.begin(), bytes.end(), 0xFF);
    CHECK_TRUE(store.mount() == Status::kEmpty);
  }
  std::vector<std::uint8_t> knowledge(kKnowledge, 0x5A), configuration(1024, 0xC3);
  const auto save = [&](std::uint8_t kind, const std::vector<std::uint8_t>& payload) {
    return store.save(kind, 1, [&](persist::RecordWriter& w) { return w.write(payload.data(), payload.size()); });
  };
  CHECK_TRUE(ok(save(persist::kKindConfiguration, configuration)));  // live beside it all year
  SaveThrottle throttle(15 * kMinute);
  std::uint32_t saves = 0;
  const int days = 365;
  for (int day = 0; day < days; ++day) {
    for (int minute = 0; minute < 16 * 60; ++minute) {
      // Every insertion learns something; the persist task looks once it ended (idle).
      const std::uint64_t now = (static_cast<std::uint64_t>(day) * 24 * 60 + minute) * kMinute;
      if (!throttle.due(now, true, false)) continue;
      throttle.saved(now);
      knowledge[0] = static_cast<std::uint8_t>(saves);
      CHECK_TRUE(ok(save(persist::kKindKnowledge, knowledge)));
      ++saves;
    }
  }
  CHECK_EQUAL(static_cast<std::uint32_t>(days * 64), saves);  // 16 h / 15 min a day
  // A year uses under a tenth of 10,000 cycles: ten years fit (arithmetic: 834 a year).
  CHECK_TRUE(store.max_sector_erases() <= 1000);
  CHECK_TRUE(store.max_sector_erases() >= 800);
  const std::uint32_t a = store.sector_erases(0), b = store.sector_erases(1);
  CHECK_TRUE(a > b ? a - b <= 1 : b - a <= 1);  // levelled: the halves take turns
}
