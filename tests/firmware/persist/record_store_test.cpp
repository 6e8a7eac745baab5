// The log-structured record store: what a save writes, which record of each kind a boot picks,
// that compaction keeps every kind, that a power cut at any erase or program step of a save or of
// a compaction leaves each kind with its old or its new record, and that wear stays even over a
// long run and matches docs/flash-store.md.
#include <cstdint>
#include <vector>

#include "core/crc.hpp"
#include "doubles/flash_storage_fake.hpp"
#include "persist/record_store.hpp"
#include "platform/ram_flash.hpp"
#include "record_store_harness.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::persist;
using ftskill::test::boot_and_load_all;
using ftskill::test::Contents;
using ftskill::test::EraseCountingStorage;
using ftskill::test::FlashStorageFake;
using ftskill::test::load_bytes;
using ftskill::test::payload_of;
using ftskill::test::save_bytes;

namespace {

constexpr std::size_t kBlock = 4096;

int st(Status s) { return static_cast<int>(s); }

std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t o) {
  return b[o] | (b[o + 1] << 8) | (b[o + 2] << 16) | (static_cast<std::uint32_t>(b[o + 3]) << 24);
}

// Save `kind` until the next save of `length` bytes would compact, with at least `compactions`
// completed (so the spare holds a stale slot and the compaction erases it).
void fill_until_next_save_compacts(RecordStore& store, std::uint8_t kind, std::size_t length,
                                   std::uint32_t compactions) {
  std::uint8_t seed = 100;
  for (int guard = 0; guard < 1000; ++guard) {
    if (store.counters().compactions >= compactions && store.free_bytes() < record_size(length)) return;
    CHECK_TRUE(ok(save_bytes(store, kind, payload_of(length, seed++))));
  }
  FAIL("the store never filled");
}

// Steps (erase + program calls) one save of `bytes` takes from the flash contents `start`.
std::size_t steps_of_save(std::size_t blocks, std::size_t block, std::size_t unit,
                          const std::vector<std::uint8_t>& start, std::uint8_t kind,
                          const std::vector<std::uint8_t>& bytes) {
  FlashStorageFake probe(blocks, block, unit);
  probe.set_bytes(start);
  RecordStore s(probe);
  (void)s.mount();
  probe.reset_counts();
  CHECK_TRUE(ok(save_bytes(s, kind, bytes)));
  return probe.steps();
}

// Lay `start` into f, boot a store on it, save `bytes` into `kind` with the power cut at `step`
// (which must fail the save), and power on again: the flash as a reboot after the cut finds it.
void save_cut_at_step(FlashStorageFake& f, const std::vector<std::uint8_t>& start, std::size_t step,
                      std::uint8_t kind, const std::vector<std::uint8_t>& bytes) {
  f.set_bytes(start);
  {
    RecordStore s(f);
    (void)s.mount();
    f.reset_counts();
    f.cut_power_at_step(step);
    CHECK_FALSE(ok(save_bytes(s, kind, bytes)));
  }
  f.power_on();
}

// After a cut save of `kind` (old contents `before`, new payload `fresh`): every other kind reads
// exactly what it had, `kind` reads its old or (if may_be_new) its new payload.
void check_old_or_new(const Contents& after, const Contents& before, std::uint8_t kind,
                      const std::vector<std::uint8_t>& fresh, bool may_be_new) {
  for (std::uint8_t k = 0; k < RecordStore::kMaxKinds; ++k) {
    if (k != kind) {
      CHECK_TRUE(after[k] == before[k]);
      continue;
    }
    const bool is_old = after[k] == before[k];
    const bool is_new = after[k] == fresh;
    CHECK_TRUE(is_old || (may_be_new && is_new));
  }
}

// For every step k of the save of `fresh` into `kind` from `start`: cut the power at k, reboot,
// check old-or-new for every kind, then check that the next save works and is what boots.
void cut_at_every_step(std::size_t blocks, std::size_t block, std::size_t unit,
                       const std::vector<std::uint8_t>& start, std::uint8_t kind,
                       const std::vector<std::uint8_t>& fresh) {
  FlashStorageFake before_flash(blocks, block, unit);
  before_flash.set_bytes(start);
  const Contents before = boot_and_load_all(before_flash);
  const std::size_t steps = steps_of_save(blocks, block, unit, start, kind, fresh);
  CHECK_TRUE(steps >= 3);
  for (std::size_t k = 0; k < steps; ++k) {
    FlashStorageFake f(blocks, block, unit);
    save_cut_at_step(f, start, k, kind, fresh);
    check_old_or_new(boot_and_load_all(f), before, kind, fresh, k + 1 == steps);
    RecordStore rebooted(f);
    (void)rebooted.mount();
    const auto again = payload_of(fresh.size(), 0x5A);
    CHECK_TRUE(ok(save_bytes(rebooted, kind, again)));
    Contents expected = before;
    expected[kind] = again;
    CHECK_TRUE(boot_and_load_all(f) == expected);
  }
}

}  // namespace

TEST_GROUP(RecordStore) {
  FlashStorageFake flash{2, kBlock, 4};
};

TEST(RecordStore, BlankFlashMountsEmpty) {
  RecordStore store(flash);
  CHECK_EQUAL(st(Status::kEmpty), st(store.mount()));
  CHECK_TRUE(store.mounted());
  CHECK_EQUAL(0u, store.kinds_present());
  CHECK_EQUAL(RecordStore::kNoSlot, store.active_slot());
  CHECK_EQUAL(0u, store.free_bytes());
  CHECK_EQUAL(0u, store.max_sector_erases());
  CHECK_EQUAL(0u, store.counters().unreadable_headers);
  CHECK_EQUAL(st(Status::kEmpty), st(store.info(0).status()));
  Status s = Status::kOk;
  CHECK_TRUE(load_bytes(store, 0, &s).empty());
  CHECK_EQUAL(st(Status::kEmpty), st(s));
  CHECK_EQUAL(0u, flash.steps());  // mounting reads only
}

TEST(RecordStore, SaveBeforeMountIsRefused) {
  RecordStore store(flash);
  CHECK_EQUAL(st(Status::kRefused), st(save_bytes(store, 0, payload_of(10, 1))));
  CHECK_EQUAL(0u, flash.steps());
}

TEST(RecordStore, KindBeyondTheCapacityIsRefused) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_EQUAL(st(Status::kInvalidArgument), st(save_bytes(store, RecordStore::kMaxKinds, payload_of(10, 1))));
  CHECK_EQUAL(st(Status::kInvalidArgument), st(store.info(RecordStore::kMaxKinds).status()));
  Status s = Status::kOk;
  (void)load_bytes(store, RecordStore::kMaxKinds, &s);
  CHECK_EQUAL(st(Status::kInvalidArgument), st(s));
  CHECK_EQUAL(0u, flash.steps());
}

TEST(RecordStore, SeveralKindsRoundTripAcrossAReset) {
  RecordStore store(flash);
  (void)store.mount();
  const std::uint8_t kinds[] = {0, 1, 5, 15};
  for (std::uint8_t k : kinds) {
    CHECK_TRUE(ok(save_bytes(store, k, payload_of(100 + 37 * k, k), static_cast<std::uint16_t>(0x0600 + k))));
  }
  CHECK_EQUAL((1u << 0) | (1u << 1) | (1u << 5) | (1u << 15), store.kinds_present());
  RecordStore after(flash);
  CHECK_EQUAL(st(Status::kOk), st(after.mount()));
  CHECK_EQUAL(store.kinds_present(), after.kinds_present());
  std::uint32_t sequence = 0;
  for (std::uint8_t k : kinds) {
    const auto expected = payload_of(100 + 37 * k, k);
    CHECK_TRUE(expected == load_bytes(after, k));
    const Result<RecordInfo> info = after.info(k);
    CHECK_TRUE(info.ok());
    CHECK_EQUAL(k, info.value().kind);
    CHECK_EQUAL(0x0600 + k, info.value().layout);
    CHECK_EQUAL(expected.size(), info.value().length);
    CHECK_EQUAL(crc32(expected.data(), expected.size()), info.value().crc);  // the payload's own CRC
    CHECK_TRUE(info.value().sequence > sequence);
    sequence = info.value().sequence;
  }
  CHECK_FALSE(after.has(2));
  CHECK_EQUAL(st(Status::kEmpty), st(after.info(2).status()));
}

TEST(RecordStore, TheNewestRecordOfAKindWins) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 3, payload_of(50, 1))));
  CHECK_TRUE(ok(save_bytes(store, 4, payload_of(60, 2))));
  CHECK_TRUE(ok(save_bytes(store, 3, payload_of(70, 3))));
  CHECK_TRUE(ok(save_bytes(store, 3, payload_of(80, 4), 0x0702)));
  RecordStore after(flash);
  (void)after.mount();
  CHECK_TRUE(payload_of(80, 4) == load_bytes(after, 3));
  CHECK_TRUE(payload_of(60, 2) == load_bytes(after, 4));
  CHECK_EQUAL(4u, after.info(3).value().sequence);
  CHECK_EQUAL(0x0702, after.info(3).value().layout);
  // The next save continues the sequence after a reset.
  CHECK_TRUE(ok(save_bytes(after, 4, payload_of(10, 5))));
  CHECK_EQUAL(5u, after.info(4).value().sequence);
}

TEST(RecordStore, SlotAndRecordHaveTheDocumentedLayout) {
  RecordStore store(flash);
  (void)store.mount();
  const auto p = payload_of(13, 9);
  CHECK_TRUE(ok(save_bytes(store, 7, p, 0x0A01)));
  const auto& b = flash.bytes();
  // Slot header.
  CHECK_EQUAL(0x474C5346u, u32_at(b, 0));
  CHECK_EQUAL('F', b[0]);
  CHECK_EQUAL(1, b[4] | (b[5] << 8));  // store format
  CHECK_EQUAL(1, b[6] | (b[7] << 8));  // erase blocks per slot
  CHECK_EQUAL(1u, u32_at(b, 8));       // generation
  CHECK_EQUAL(0u, u32_at(b, 12));      // erase counts: blank flash, never erased
  CHECK_EQUAL(0u, u32_at(b, 16));
  CHECK_EQUAL(crc32(b.data(), 20), u32_at(b, 20));
  CHECK_EQUAL(0x4B4F4C53u, u32_at(b, 24));
  CHECK_EQUAL(0xFFFFFFFFu, u32_at(b, 28));
  // Record header at 32, payload at 64, padded to 8 bytes with 0xFF.
  CHECK_EQUAL(0x43525346u, u32_at(b, 32));
  CHECK_EQUAL(7, b[36]);
  CHECK_EQUAL(1, b[37]);
  CHECK_EQUAL(0x0A01, b[38] | (b[39] << 8));
  CHECK_EQUAL(1u, u32_at(b, 40));
  CHECK_EQUAL(13u, u32_at(b, 44));
  CHECK_EQUAL(crc32(p.data(), p.size()), u32_at(b, 48));
  CHECK_EQUAL(crc32(b.data() + 32, 20), u32_at(b, 52));
  CHECK_EQUAL(0x4B4F4352u, u32_at(b, 56));
  CHECK_EQUAL(0xFFFFFFFFu, u32_at(b, 60));
  for (std::size_t i = 0; i < p.size(); ++i) CHECK_EQUAL(p[i], b[64 + i]);
  for (std::size_t i = 64 + p.size(); i < 64 + 16; ++i) CHECK_EQUAL(0xFF, b[i]);
  CHECK_EQUAL(record_size(13), 48u);
  CHECK_EQUAL(kBlock - 32 - 48, store.free_bytes());
  for (std::size_t i = 80; i < 2 * kBlock; ++i) CHECK_EQUAL(0xFF, b[i]);  // nothing else written
}

TEST(RecordStore, CompactionKeepsEveryKindAndTheSlotsTakeTurns) {
  RecordStore store(flash);
  (void)store.mount();
  Contents expected;
  for (std::uint8_t k = 1; k <= 6; ++k) {
    expected[k] = payload_of(40 + 20 * k, k);
    CHECK_TRUE(ok(save_bytes(store, k, expected[k])));
  }
  std::uint8_t last_slot = store.active_slot();
  std::uint32_t last_generation = store.generation();
  for (std::uint8_t round = 0; round < 40; ++round) {
    expected[0] = payload_of(700, round);
    CHECK_TRUE(ok(save_bytes(store, 0, expected[0])));
    if (store.generation() != last_generation) {  // this save compacted
      CHECK_EQUAL(last_generation + 1, store.generation());
      CHECK_EQUAL(1 - last_slot, store.active_slot());
      last_slot = store.active_slot();
      last_generation = store.generation();
    }
    CHECK_TRUE(boot_and_load_all(flash) == expected);
  }
  CHECK_TRUE(store.counters().compactions >= 6);
  RecordStore after(flash);
  (void)after.mount();
  CHECK_EQUAL(store.generation(), after.generation());
  CHECK_EQUAL(store.active_slot(), after.active_slot());
  CHECK_EQUAL(store.free_bytes(), after.free_bytes());
  CHECK_EQUAL(store.live_bytes(), after.live_bytes());
  CHECK_EQUAL(0u, after.counters().torn_records + after.counters().corrupt_records +
                      after.counters().unreadable_headers);
}

TEST(RecordStore, EraseCountsAreKeptInFlashAndEven) {
  EraseCountingStorage counted(flash);
  RecordStore store(counted);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 1, payload_of(100, 1))));
  for (int i = 0; i < 60; ++i) CHECK_TRUE(ok(save_bytes(store, 0, payload_of(900, static_cast<std::uint8_t>(i)))));
  CHECK_EQUAL(counted.erases()[0], store.sector_erases(0));
  CHECK_EQUAL(counted.erases()[1], store.sector_erases(1));
  CHECK_TRUE(store.sector_erases(0) >= 5);
  const std::uint32_t a = store.sector_erases(0), b = store.sector_erases(1);
  CHECK_TRUE((a > b ? a - b : b - a) <= 1);
  // Compactions: the first save (blank slot 0) and the first compaction (blank slot 1) erase nothing.
  CHECK_EQUAL(store.counters().compactions, a + b + 2);
  RecordStore after(flash);
  (void)after.mount();
  CHECK_EQUAL(a, after.sector_erases(0));
  CHECK_EQUAL(b, after.sector_erases(1));
  CHECK_EQUAL(a > b ? a : b, after.max_sector_erases());
  CHECK_EQUAL(0u, after.sector_erases(2));  // no such block
}

TEST(RecordStore, SlotsOfSeveralBlocksEraseTogether) {
  FlashStorageFake four(4, 1024, 4);
  EraseCountingStorage counted(four);
  RecordStore store(counted);
  (void)store.mount();
  Contents expected;
  expected[2] = payload_of(300, 2);
  CHECK_TRUE(ok(save_bytes(store, 2, expected[2])));
  for (int i = 0; i < 30; ++i) {
    expected[9] = payload_of(600, static_cast<std::uint8_t>(i));
    CHECK_TRUE(ok(save_bytes(store, 9, expected[9])));
  }
  CHECK_TRUE(boot_and_load_all(four) == expected);
  CHECK_EQUAL(2048u, store.slot_size());
  const auto& e = counted.erases();
  CHECK_TRUE(e[0] >= 2);
  CHECK_EQUAL(e[0], e[1]);
  CHECK_EQUAL(e[2], e[3]);
  CHECK_EQUAL(e[0], store.sector_erases(1));
  CHECK_EQUAL(e[3], store.sector_erases(3));
}

TEST(RecordStore, ARecordThatDoesNotFitIsRefusedAndNothingChanges) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 1, payload_of(1500, 1))));
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(1000, 2))));
  const std::vector<std::uint8_t> start = flash.bytes();
  flash.reset_counts();
  // Larger than any slot.
  CHECK_EQUAL(st(Status::kFull), st(save_bytes(store, 0, payload_of(store.max_payload() + 1, 3))));
  // Fits an empty slot, but not beside kind 1's record even after compaction.
  CHECK_EQUAL(st(Status::kFull), st(save_bytes(store, 0, payload_of(store.max_payload() - 1000, 4))));
  // What an image transfer would announce as the largest image of kind 0, and one byte more.
  CHECK_EQUAL(store.slot_size() - kSlotHeaderSize - record_size(1500) - kRecordHeaderSize, store.capacity_for(0));
  CHECK_EQUAL(st(Status::kFull), st(save_bytes(store, 0, payload_of(store.capacity_for(0) + 1, 4))));
  CHECK_EQUAL(0u, flash.steps());  // decided before any flash was touched
  CHECK_TRUE(start == flash.bytes());
  CHECK_EQUAL(3u, store.counters().full_refusals);
  CHECK_EQUAL(3u, store.counters().save_failures);
  CHECK_EQUAL(2u, store.kind_count());
  CHECK_EQUAL(0u, store.capacity_for(RecordStore::kMaxKinds));
  CHECK_TRUE(payload_of(1000, 2) == load_bytes(store, 0));
  // Replacing kind 1 itself with the largest record that fits beside kind 0 works (compaction
  // does not copy the record being replaced).
  const std::size_t beside = store.slot_size() - kSlotHeaderSize - record_size(1000) - kRecordHeaderSize;
  CHECK_EQUAL(beside, store.capacity_for(1));
  CHECK_TRUE(ok(save_bytes(store, 1, payload_of(beside, 5))));
  CHECK_TRUE(payload_of(beside, 5) == load_bytes(store, 1));
  CHECK_EQUAL(0u, store.free_bytes());
  // A record alone in an empty slot may take max_payload().
  FlashStorageFake empty(2, kBlock, 4);
  RecordStore fresh(empty);
  (void)fresh.mount();
  CHECK_TRUE(ok(save_bytes(fresh, 0, payload_of(fresh.max_payload(), 6))));
}

TEST(RecordStore, CorruptPayloadIsSkippedAndCountedAndTheOlderRecordLoads) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(200, 1))));
  const std::size_t newest = kSlotHeaderSize + record_size(200);
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(200, 2))));
  CHECK_TRUE(ok(save_bytes(store, 1, payload_of(50, 3))));
  flash.flip_bit(newest + kRecordHeaderSize + 77, 5);
  // The mounted store sees it at load.
  Status s = Status::kOk;
  CHECK_TRUE(load_bytes(store, 0, &s).empty());
  CHECK_EQUAL(st(Status::kCorrupt), st(s));
  RecordStore after(flash);
  CHECK_EQUAL(st(Status::kOk), st(after.mount()));
  CHECK_TRUE(payload_of(200, 1) == load_bytes(after, 0));
  CHECK_TRUE(payload_of(50, 3) == load_bytes(after, 1));
  CHECK_EQUAL(1u, after.counters().corrupt_records);
  CHECK_EQUAL(0u, after.counters().unreadable_headers);
  // Saving goes on after the records already there.
  CHECK_TRUE(ok(save_bytes(after, 0, payload_of(200, 4))));
  CHECK_TRUE(payload_of(200, 4) == boot_and_load_all(flash)[0]);
}

TEST(RecordStore, DamagedHeaderDoesNotHideTheRecordsBehindIt) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(300, 1))));
  CHECK_TRUE(ok(save_bytes(store, 1, payload_of(40, 2))));
  CHECK_TRUE(ok(save_bytes(store, 2, payload_of(90, 3))));
  flash.flip_bit(kSlotHeaderSize + 12, 1);  // kind 0's length field
  RecordStore after(flash);
  (void)after.mount();
  CHECK_FALSE(after.has(0));
  CHECK_TRUE(payload_of(40, 2) == load_bytes(after, 1));
  CHECK_TRUE(payload_of(90, 3) == load_bytes(after, 2));
  CHECK_EQUAL(1u, after.counters().unreadable_headers);
  CHECK_EQUAL(store.free_bytes(), after.free_bytes());
  CHECK_TRUE(ok(save_bytes(after, 0, payload_of(300, 4))));
  const Contents c = boot_and_load_all(flash);
  CHECK_TRUE(payload_of(300, 4) == c[0]);
  CHECK_TRUE(payload_of(90, 3) == c[2]);
}

TEST(RecordStore, ARecordCutBeforeItsCommitIsSkippedAndCounted) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(300, 1))));
  const std::size_t free_before = store.free_bytes();
  flash.reset_counts();
  flash.cut_power_at_step(2);  // header, first payload chunk, second payload chunk: cut
  CHECK_EQUAL(st(Status::kIoError), st(save_bytes(store, 0, payload_of(300, 2))));
  flash.power_on();
  RecordStore after(flash);
  (void)after.mount();
  CHECK_TRUE(payload_of(300, 1) == load_bytes(after, 0));
  CHECK_EQUAL(1u, after.counters().torn_records);
  CHECK_EQUAL(0u, store.free_bytes());  // the store that saw the error appends no more
  CHECK_EQUAL(free_before - record_size(300), after.free_bytes());  // after a reboot: after the torn record
}

TEST(RecordStore, SerialiserErrorOnTheFirstPassTouchesNothing) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(30, 1))));
  flash.reset_counts();
  CHECK_EQUAL(st(Status::kBusy), st(store.save(0, 1, [](RecordWriter&) { return Status::kBusy; })));
  CHECK_EQUAL(0u, flash.steps());
  CHECK_TRUE(payload_of(30, 1) == load_bytes(store, 0));
}

TEST(RecordStore, SerialiserThatChangesBetweenThePassesIsNotCommitted) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(30, 1))));
  int pass = 0;
  auto drifting = [&](RecordWriter& w) {
    const auto bytes = payload_of(40, static_cast<std::uint8_t>(++pass));
    return w.write(bytes.data(), bytes.size());
  };
  CHECK_EQUAL(st(Status::kCorrupt), st(store.save(0, 1, drifting)));
  auto longer = [&](RecordWriter& w) {
    const auto bytes = payload_of(pass++ == 2 ? 40 : 48, 7);
    return w.write(bytes.data(), bytes.size());
  };
  CHECK_EQUAL(st(Status::kCorrupt), st(store.save(0, 1, longer)));
  CHECK_TRUE(payload_of(30, 1) == load_bytes(store, 0));
  CHECK_TRUE(payload_of(30, 1) == boot_and_load_all(flash)[0]);
  // The suspect tail takes no more appends: the next save compacts into the other slot.
  CHECK_EQUAL(0u, store.free_bytes());
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(30, 2))));
  CHECK_EQUAL(1, store.active_slot());
  CHECK_TRUE(payload_of(30, 2) == boot_and_load_all(flash)[0]);
}

TEST(RecordStore, SilentlyFailedProgrammingIsCaughtBeforeTheCommit) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 0, payload_of(40, 1))));
  const std::size_t next = kSlotHeaderSize + record_size(40);
  flash.set_stuck_bit(next + kRecordHeaderSize + 5, 0);
  auto bytes = payload_of(40, 2);
  bytes[5] = 0xFE;
  CHECK_EQUAL(st(Status::kCorrupt), st(save_bytes(store, 0, bytes)));
  CHECK_EQUAL(1u, store.counters().verify_failures);
  for (std::size_t i = 0; i < 4; ++i) CHECK_EQUAL(0xFF, flash.bytes()[next + kRecordCommitOffset + i]);
  CHECK_TRUE(payload_of(40, 1) == boot_and_load_all(flash)[0]);
}

TEST(RecordStore, UnsupportedGeometryIsRefused) {
  FlashStorageFake single(1, kBlock, 4);
  RecordStore a(single);
  CHECK_EQUAL(st(Status::kNotSupported), st(a.mount()));
  CHECK_EQUAL(st(Status::kRefused), st(save_bytes(a, 0, payload_of(10, 1))));
  FlashStorageFake odd(3, kBlock, 4);
  RecordStore b(odd);
  CHECK_EQUAL(st(Status::kNotSupported), st(b.mount()));
  FlashStorageFake wide(2, kBlock, 16);
  RecordStore c(wide);
  CHECK_EQUAL(st(Status::kNotSupported), st(c.mount()));
  FlashStorageFake tiny(2, 64, 4);  // a slot smaller than a header and one record
  RecordStore d(tiny);
  CHECK_EQUAL(st(Status::kNotSupported), st(d.mount()));
  CHECK_EQUAL(0u, single.steps() + odd.steps() + wide.steps() + tiny.steps());
}

TEST(RecordStore, AReadErrorAtMountLeavesTheStoreUnmounted) {
  RecordStore store(flash);
  flash.cut_power_at_step(0);
  CHECK_FALSE(ok(flash.erase(0)));  // the power goes: every later call fails
  CHECK_EQUAL(st(Status::kIoError), st(store.mount()));
  CHECK_FALSE(store.mounted());
  CHECK_EQUAL(st(Status::kRefused), st(save_bytes(store, 0, payload_of(10, 1))));
}

TEST(RecordStore, GenerationsCompareAcrossTheWrap) {
  RecordStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, 1, payload_of(100, 1))));
  fill_until_next_save_compacts(store, 0, 900, 2);
  const std::uint8_t active = store.active_slot();
  const Contents expected = boot_and_load_all(flash);
  // Give the active slot generation 0 and the stale one 0xFFFFFFFF (older, before the wrap).
  std::vector<std::uint8_t> raw = flash.bytes();
  auto rewrite = [&](std::size_t base, std::uint32_t generation) {
    for (int i = 0; i < 4; ++i) raw[base + 8 + i] = static_cast<std::uint8_t>(generation >> (8 * i));
    const std::uint32_t crc = crc32(raw.data() + base, 20);
    for (int i = 0; i < 4; ++i) raw[base + 20 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  };
  rewrite(active * kBlock, 0u);
  rewrite((1 - active) * kBlock, 0xFFFFFFFFu);
  flash.set_bytes(raw);
  RecordStore after(flash);
  (void)after.mount();
  CHECK_EQUAL(active, after.active_slot());
  CHECK_EQUAL(0u, after.generation());
  CHECK_TRUE(boot_and_load_all(flash) == expected);
  // The next compaction writes generation 1 into the other slot, and it wins.
  fill_until_next_save_compacts(after, 0, 900, after.counters().compactions);
  CHECK_TRUE(ok(save_bytes(after, 0, payload_of(900, 7))));
  CHECK_EQUAL(1u, after.generation());
  RecordStore again(flash);
  (void)again.mount();
  CHECK_EQUAL(1 - active, again.active_slot());
  CHECK_TRUE(payload_of(900, 7) == load_bytes(again, 0));
}

TEST(RecordStore, ForeignBytesAreErasedBeforeTheFirstSave) {
  std::vector<std::uint8_t> junk(2 * kBlock);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>(i * 7 + 3);
  flash.set_bytes(junk);
  RecordStore store(flash);
  CHECK_EQUAL(st(Status::kEmpty), st(store.mount()));
  CHECK_TRUE(ok(save_bytes(store, 4, payload_of(100, 1))));
  CHECK_EQUAL(1u, store.sector_erases(0));
  CHECK_TRUE(payload_of(100, 1) == boot_and_load_all(flash)[4]);
}

// The central property, for an append (no compaction) and for every program unit.
TEST(RecordStore, PowerCutAtEveryStepOfAnAppendLeavesEachKindOldOrNew) {
  for (std::size_t unit : {1u, 4u, 8u}) {
    FlashStorageFake base(2, kBlock, unit);
    {
      RecordStore s(base);
      (void)s.mount();
      CHECK_TRUE(ok(save_bytes(s, 0, payload_of(500, 1))));
      CHECK_TRUE(ok(save_bytes(s, 3, payload_of(200, 2))));
      CHECK_TRUE(s.free_bytes() > record_size(700));
    }
    cut_at_every_step(2, kBlock, unit, base.bytes(), 0, payload_of(700, 3));  // replaces a record
    cut_at_every_step(2, kBlock, unit, base.bytes(), 6, payload_of(300, 4));  // a kind's first record
  }
}

// The same for a save that compacts (erase of the stale spare, copies, new record, slot commit),
// with one block and two blocks a slot.
TEST(RecordStore, PowerCutAtEveryStepOfACompactionLeavesEachKindOldOrNew) {
  struct Geometry {
    std::size_t blocks, block, unit;
  };
  for (const Geometry g : {Geometry{2, kBlock, 4}, Geometry{2, kBlock, 1}, Geometry{2, kBlock, 8},
                           Geometry{4, kBlock / 2, 4}}) {
    FlashStorageFake base(g.blocks, g.block, g.unit);
    {
      RecordStore s(base);
      (void)s.mount();
      CHECK_TRUE(ok(save_bytes(s, 1, payload_of(150, 1))));
      CHECK_TRUE(ok(save_bytes(s, 2, payload_of(77, 2))));
      CHECK_TRUE(ok(save_bytes(s, 15, payload_of(8, 3))));
      fill_until_next_save_compacts(s, 0, 700, 2);
    }
    const auto fresh = payload_of(700, 4);
    const std::size_t steps = steps_of_save(g.blocks, g.block, g.unit, base.bytes(), 0, fresh);
    CHECK_TRUE(steps > 2 + g.blocks / 2);  // erase, slot header, copies, record, commits
    cut_at_every_step(g.blocks, g.block, g.unit, base.bytes(), 0, fresh);
    cut_at_every_step(g.blocks, g.block, g.unit, base.bytes(), 1, payload_of(3000, 5));  // kind 0 is copied
  }
}

TEST(RecordStore, PowerCutAtEveryStepOfTheFirstSaveLeavesTheFlashEmptyOrWithTheRecord) {
  FlashStorageFake blank(2, kBlock, 4);
  cut_at_every_step(2, kBlock, 4, blank.bytes(), 0, payload_of(900, 1));
}

// Two cuts in a row: a compaction cut at step k, then the save that follows cut at step j.
TEST(RecordStore, PowerCutsInTwoSavesInARowLeaveEachKindOldOrNew) {
  FlashStorageFake base(2, kBlock, 4);
  {
    RecordStore s(base);
    (void)s.mount();
    CHECK_TRUE(ok(save_bytes(s, 1, payload_of(150, 1))));
    fill_until_next_save_compacts(s, 0, 700, 1);
  }
  const Contents before = boot_and_load_all(base);
  const auto first = payload_of(700, 2);
  const auto second = payload_of(700, 3);
  const std::size_t steps = steps_of_save(2, kBlock, 4, base.bytes(), 0, first);
  for (std::size_t k = 0; k + 1 < steps; ++k) {
    FlashStorageFake f(2, kBlock, 4);
    save_cut_at_step(f, base.bytes(), k, 0, first);
    const std::vector<std::uint8_t> cut_once = f.bytes();
    check_old_or_new(boot_and_load_all(f), before, 0, first, false);
    const std::size_t steps2 = steps_of_save(2, kBlock, 4, cut_once, 0, second);
    for (std::size_t j = 0; j < steps2; ++j) {
      save_cut_at_step(f, cut_once, j, 0, second);
      check_old_or_new(boot_and_load_all(f), before, 0, second, j + 1 == steps2);
    }
  }
}

// The wear arithmetic of docs/flash-store.md, run: the board's partition (sectors 10 and 11,
// 2 x 128 KiB, program unit 4), the largest knowledge image (KB of 128 entries + 256-category
// ARTMAP weights) saved 100,000 times and a 1 KiB configuration every 100th save. The erases per
// sector are even and what the document's formula predicts, and the save interval it derives
// keeps 10 years of one insertion a minute, 16 hours a day, under 10,000 cycles a sector.
TEST(RecordStore, LongRunWearsBothSectorsEvenlyAsTheArithmeticSays) {
  constexpr std::size_t kSector = 128 * 1024;
  constexpr std::size_t kKnowledge = 4 + (20 + 128 * 13) + (10 + 256 * (4 * 6 + 2) + 16 * 4 * 6);  // 8,738 B
  constexpr std::size_t kConfiguration = 1024;
  constexpr int kSaves = 100000;
  std::vector<std::uint8_t> bytes(2 * kSector);
  RamFlash ram(bytes.data(), 2, kSector, 4);
  EraseCountingStorage counted(ram);
  RecordStore store(counted);
  (void)store.mount();
  std::vector<std::uint8_t> knowledge = payload_of(kKnowledge, 1);
  std::vector<std::uint8_t> configuration = payload_of(kConfiguration, 2);
  auto whole = [](const std::vector<std::uint8_t>& b) {
    return [&b](RecordWriter& w) { return w.write(b.data(), b.size()); };
  };
  CHECK_TRUE(ok(store.save(kKindConfiguration, 1, whole(configuration))));
  // The document's model: a save appends when it fits, else starts the other slot with the other
  // kinds' records and itself. An independent count of the same rule.
  std::size_t model_cursor = kSlotHeaderSize + record_size(kConfiguration);
  std::uint32_t model_compactions = 1;
  for (int i = 0; i < kSaves; ++i) {
    knowledge[static_cast<std::size_t>(i) % kKnowledge] ^= 0x5A;
    CHECK_TRUE(ok(store.save(kKindKnowledge, 0x0601, whole(knowledge))));
    std::size_t need = record_size(kKnowledge);
    std::size_t others = record_size(kConfiguration);
    if (i % 100 == 99) {
      configuration[static_cast<std::size_t>(i) % kConfiguration] ^= 0x33;
      CHECK_TRUE(ok(store.save(kKindConfiguration, 1, whole(configuration))));
    }
    // (the model runs the knowledge save, then the configuration save when there was one)
    if (model_cursor + need <= kSector) {
      model_cursor += need;
    } else {
      model_cursor = kSlotHeaderSize + others + need;
      ++model_compactions;
    }
    if (i % 100 == 99) {
      need = record_size(kConfiguration);
      others = record_size(kKnowledge);
      if (model_cursor + need <= kSector) {
        model_cursor += need;
      } else {
        model_cursor = kSlotHeaderSize + others + need;
        ++model_compactions;
      }
    }
  }
  CHECK_EQUAL(model_compactions, store.counters().compactions);
  const std::uint32_t e0 = counted.erases()[0], e1 = counted.erases()[1];
  CHECK_EQUAL(e0, store.sector_erases(0));
  CHECK_EQUAL(e1, store.sector_erases(1));
  CHECK_TRUE((e0 > e1 ? e0 - e1 : e1 - e0) <= 1);  // even wear
  CHECK_EQUAL(model_compactions, e0 + e1 + 2);      // the first two slots were blank
  // Knowledge saves alone: 1 + floor((131072 - 32 - 1056 - 8776) / 8776) = 14 a compaction.
  CHECK_EQUAL(8776u, record_size(kKnowledge));
  CHECK_EQUAL(14u, 1 + (kSector - kSlotHeaderSize - record_size(kConfiguration) - record_size(kKnowledge)) /
                           record_size(kKnowledge));
  // ~7,200 compactions for 101,000 saves; each sector ~3,600 erases.
  CHECK_TRUE(e0 > 3500 && e0 < 3700);
  // Ten years of one insertion a minute, 16 hours a day, one knowledge save every 15 insertions:
  // the erases per sector this run measured, scaled, stay under the 10,000 cycles.
  const double insertions = 10.0 * 365.0 * 16.0 * 60.0;  // 3,504,000
  const double saves = insertions / 15.0;
  const double erases_per_sector = saves * static_cast<double>(e0 > e1 ? e0 : e1) / kSaves;
  CHECK_TRUE(erases_per_sector < 10000.0);
  CHECK_TRUE(erases_per_sector > 8000.0);  // and the margin is what the document says (~17 %)
  // Saving at every insertion would not: ~125,000 erases a sector.
  CHECK_TRUE(insertions * (e0 > e1 ? e0 : e1) / kSaves > 100000.0);
  // Everything still loads.
  RecordStore after(ram);
  CHECK_EQUAL(st(Status::kOk), st(after.mount()));
  CHECK_TRUE(knowledge == load_bytes(after, kKindKnowledge));
  CHECK_TRUE(configuration == load_bytes(after, kKindConfiguration));
}
