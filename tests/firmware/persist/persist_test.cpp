// The flash image store: what a save writes, which slot a boot picks, and that a power cut at
// any erase or program step of a save never loses the last completed save nor loads garbage.
#include <cstdint>
#include <memory>
#include <vector>

#include "artmap/artmap.hpp"
#include "core/motion.hpp"
#include "core/crc.hpp"
#include "doubles/flash_storage_fake.hpp"
#include "persist/persist.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::persist;
using ftskill::test::FlashStorageFake;

namespace {

constexpr std::uint16_t kLayout = 0x0A01;

std::vector<std::uint8_t> payload_of(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + 31 * i + (i >> 5));
  return v;
}

Status save_bytes(FlashImageStore& store, const std::vector<std::uint8_t>& bytes, std::uint16_t layout = kLayout) {
  return store.save(layout, [&](ImageWriter& w) {
    // Several writes of odd sizes, as a real serialiser makes them.
    std::size_t done = 0;
    std::size_t piece = 1;
    while (done < bytes.size()) {
      const std::size_t n = bytes.size() - done < piece ? bytes.size() - done : piece;
      const Status s = w.write(bytes.data() + done, n);
      if (!ok(s)) return s;
      done += n;
      piece = piece * 3 % 97 + 1;
    }
    return Status::kOk;
  });
}

// Boot: a fresh store over the storage; the loaded payload, or empty when there is none.
std::vector<std::uint8_t> boot_and_load(FlashImageStore& store, Status* load_status = nullptr) {
  std::vector<std::uint8_t> out;
  (void)store.mount();
  const Status s = store.load([&](ImageReader& r, const ImageInfo& info) {
    out.resize(info.length);
    return r.read(out.data(), out.size());
  });
  if (load_status != nullptr) *load_status = s;
  if (!ok(s)) out.clear();
  return out;
}

}  // namespace

TEST_GROUP(FlashImageStore) {
  FlashStorageFake flash{4, 1024, 4};
};

TEST(FlashImageStore, BlankFlashMountsEmpty) {
  FlashImageStore store(flash);
  CHECK_EQUAL(static_cast<int>(Status::kEmpty), static_cast<int>(store.mount()));
  CHECK_FALSE(store.has_image());
  CHECK_EQUAL(0u, store.counters().invalid_slots);
  CHECK_EQUAL(static_cast<int>(Status::kEmpty),
              static_cast<int>(store.load([](ImageReader&, const ImageInfo&) { return Status::kOk; })));
}

TEST(FlashImageStore, SaveBeforeMountIsRefused) {
  FlashImageStore store(flash);
  CHECK_EQUAL(static_cast<int>(Status::kRefused), static_cast<int>(save_bytes(store, payload_of(10, 1))));
  CHECK_EQUAL(0u, flash.steps());
}

TEST(FlashImageStore, SavedImageHasTheDocumentedLayout) {
  FlashImageStore store(flash);
  (void)store.mount();
  const auto p = payload_of(100, 9);
  CHECK_TRUE(ok(save_bytes(store, p)));
  const auto& b = flash.bytes();
  auto u32 = [&](std::size_t o) { return b[o] | (b[o + 1] << 8) | (b[o + 2] << 16) | (static_cast<std::uint32_t>(b[o + 3]) << 24); };
  CHECK_EQUAL(0x4B545346u, u32(0));
  CHECK_EQUAL('F', b[0]);
  CHECK_EQUAL(1, b[4] | (b[5] << 8));
  CHECK_EQUAL(kLayout, b[6] | (b[7] << 8));
  CHECK_EQUAL(1u, u32(8));
  CHECK_EQUAL(100u, u32(12));
  // CRC-32 over the payload, then header bytes 0..15 (independently recomputed here).
  std::vector<std::uint8_t> covered(p);
  covered.insert(covered.end(), b.begin(), b.begin() + 16);
  CHECK_EQUAL(crc32(covered.data(), covered.size()), u32(16));
  CHECK_EQUAL(0xFFFFFFFFu, u32(20));
  CHECK_EQUAL(0x214D4D43u, u32(28));
  for (std::size_t i = 0; i < p.size(); ++i) CHECK_EQUAL(p[i], b[32 + i]);
  CHECK_EQUAL(0xFF, b[32 + p.size()]);  // nothing beyond the payload
}

TEST(FlashImageStore, SavesAlternateSlotsAndTheNewestWinsAtBoot) {
  FlashImageStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, payload_of(50, 1))));
  CHECK_EQUAL(0, store.current().slot);
  CHECK_TRUE(ok(save_bytes(store, payload_of(60, 2))));
  CHECK_EQUAL(1, store.current().slot);
  CHECK_TRUE(ok(save_bytes(store, payload_of(70, 3))));
  CHECK_EQUAL(0, store.current().slot);
  CHECK_EQUAL(3u, store.current().sequence);
  FlashImageStore after_reset(flash);
  CHECK_TRUE(payload_of(70, 3) == boot_and_load(after_reset));
  CHECK_EQUAL(3u, after_reset.current().sequence);
  CHECK_EQUAL(kLayout, after_reset.current().layout);
}

TEST(FlashImageStore, CorruptNewestSlotFallsBackToTheOlderImage) {
  FlashImageStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, payload_of(50, 1))));
  CHECK_TRUE(ok(save_bytes(store, payload_of(60, 2))));  // slot 1, newest
  flash.flip_bit(2048 + 32 + 10, 3);
  FlashImageStore after(flash);
  CHECK_TRUE(payload_of(50, 1) == boot_and_load(after));
  CHECK_EQUAL(1u, after.counters().invalid_slots);
}

TEST(FlashImageStore, SilentlyFailedProgrammingIsCaughtBeforeTheImageBecomesCurrent) {
  FlashImageStore store(flash);
  (void)store.mount();
  const auto old_image = payload_of(40, 1);
  CHECK_TRUE(ok(save_bytes(store, old_image)));  // slot 0
  flash.set_stuck_bit(2048 + 32 + 5, 0);        // a cell of slot 1's payload that will not program
  auto next = payload_of(40, 2);
  next[5] = 0xFE;                               // needs that bit cleared
  CHECK_EQUAL(static_cast<int>(Status::kCorrupt), static_cast<int>(save_bytes(store, next)));
  CHECK_EQUAL(1u, store.counters().verify_failures);
  CHECK_EQUAL(0, store.current().slot);          // still the old image
  for (std::size_t i = 0; i < 4; ++i) CHECK_EQUAL(0xFF, flash.bytes()[2048 + 28 + i]);  // no commit mark
  FlashImageStore after(flash);
  CHECK_TRUE(old_image == boot_and_load(after));
}

TEST(FlashImageStore, SequenceNumbersCompareAcrossTheWrap) {
  // Build two committed images by hand with sequences 0xFFFFFFFF and 0 (newer after the wrap).
  FlashImageStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, payload_of(20, 1))));
  std::vector<std::uint8_t> raw = flash.bytes();
  auto rewrite = [&](std::size_t base, std::uint32_t seq) {
    for (int i = 0; i < 4; ++i) raw[base + 8 + i] = static_cast<std::uint8_t>(seq >> (8 * i));
    std::vector<std::uint8_t> covered(raw.begin() + base + 32, raw.begin() + base + 32 + 20);
    covered.insert(covered.end(), raw.begin() + base, raw.begin() + base + 16);
    const std::uint32_t crc = crc32(covered.data(), covered.size());
    for (int i = 0; i < 4; ++i) raw[base + 16 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  };
  for (std::size_t i = 0; i < 2048; ++i) raw[2048 + i] = raw[i];
  raw[2048 + 32] ^= 0x01;  // the second image's payload differs
  rewrite(0, 0xFFFFFFFFu);
  rewrite(2048, 0u);
  flash.set_bytes(raw);
  FlashImageStore after(flash);
  CHECK_TRUE(ok(after.mount()));
  CHECK_EQUAL(1, after.current().slot);
  CHECK_EQUAL(0u, after.current().sequence);
}

TEST(FlashImageStore, PayloadLargerThanASlotIsRefusedAndTheOldImageStays) {
  FlashImageStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, payload_of(30, 1))));
  CHECK_EQUAL(static_cast<int>(Status::kFull), static_cast<int>(save_bytes(store, payload_of(2048 - 31, 2))));
  CHECK_EQUAL(1u, store.counters().save_failures);
  FlashImageStore after(flash);
  CHECK_TRUE(payload_of(30, 1) == boot_and_load(after));
  // Exactly the maximum fits.
  CHECK_TRUE(ok(save_bytes(store, payload_of(store.max_payload(), 3))));
}

TEST(FlashImageStore, SerialiserErrorAbortsTheSave) {
  FlashImageStore store(flash);
  (void)store.mount();
  CHECK_TRUE(ok(save_bytes(store, payload_of(30, 1))));
  CHECK_EQUAL(static_cast<int>(Status::kBusy),
              static_cast<int>(store.save(kLayout, [](ImageWriter&) { return Status::kBusy; })));
  FlashImageStore after(flash);
  CHECK_TRUE(payload_of(30, 1) == boot_and_load(after));
}

TEST(FlashImageStore, UnsupportedGeometryIsReported) {
  FlashStorageFake odd(3, 1024, 4);
  FlashImageStore a(odd);
  CHECK_EQUAL(static_cast<int>(Status::kNotSupported), static_cast<int>(a.mount()));
  FlashStorageFake wide(2, 1024, 8);
  FlashImageStore b(wide);
  CHECK_EQUAL(static_cast<int>(Status::kNotSupported), static_cast<int>(b.mount()));
}

// The central property. For every step k of a save (each erase and each program call), cut the
// power at k, reboot, and check what loads: the previous image if the save did not complete, the
// new one if it did (a cut inside the very last step, the commit mark, may land either way), and
// never anything else. Then power on and save again over whatever the cut left, which must work.
TEST(FlashImageStore, PowerCutAtEveryStepOfASaveLoadsTheOldOrTheNewImage) {
  for (std::size_t unit : {1u, 4u}) {
    for (bool first_save : {true, false}) {
      const auto old_image = payload_of(700, 11);
      const auto new_image = payload_of(900, 77);
      // Count the steps of one save from the starting state.
      FlashStorageFake base(4, 1024, unit);
      {
        FlashImageStore s(base);
        (void)s.mount();
        if (!first_save) CHECK_TRUE(ok(save_bytes(s, old_image)));
      }
      const std::vector<std::uint8_t> start = base.bytes();
      std::size_t steps = 0;
      {
        FlashStorageFake probe(4, 1024, unit);
        probe.set_bytes(start);
        FlashImageStore s(probe);
        (void)s.mount();
        CHECK_TRUE(ok(save_bytes(s, new_image)));
        steps = probe.steps();
      }
      CHECK_TRUE(steps > 10);
      for (std::size_t k = 0; k < steps; ++k) {
        FlashStorageFake f(4, 1024, unit);
        f.set_bytes(start);
        FlashImageStore s(f);
        (void)s.mount();
        f.cut_power_at_step(k);
        const Status saved = save_bytes(s, new_image);
        CHECK_FALSE(ok(saved));
        f.power_on();
        FlashImageStore rebooted(f);
        const auto loaded = boot_and_load(rebooted);
        const bool is_old = first_save ? loaded.empty() : loaded == old_image;
        const bool is_new = loaded == new_image;
        if (k + 1 < steps) {
          CHECK_TRUE(is_old);
        } else {
          CHECK_TRUE(is_old || is_new);
        }
        // The next save after the cut completes and is what the following boot loads.
        CHECK_TRUE(ok(save_bytes(rebooted, new_image)));
        FlashImageStore again(f);
        CHECK_TRUE(new_image == boot_and_load(again));
      }
    }
  }
}

// The same property over a sequence of saves with cuts in between: after every boot the loaded
// network is the one of the last save that returned kOk.
TEST(FlashImageStore, ArtmapWeightsSurviveRepeatedPowerCuts) {
  using Net = artmap::FuzzyArtmap<6, 32, 8>;
  FlashStorageFake f(4, 1024, 4);
  std::unique_ptr<Net> net(new Net());
  std::vector<std::uint8_t> last_completed;
  std::size_t cut_step = 3;
  for (int round = 0; round < 12; ++round) {
    Unorm p[6], m[6];
    for (int i = 0; i < 6; ++i) p[i] = static_cast<Unorm>((round * 2711 + i * 977) % 32769);
    motion_vector(static_cast<MotionPrimitive>(round % 12), m);
    (void)net->learn(p, m);
    FlashImageStore store(f);
    (void)store.mount();
    f.reset_counts();
    if (round % 3 == 2) f.cut_power_at_step(cut_step++ % 9);
    const Status s = store.save(kLayout, [&](ImageWriter& w) { return net->export_weights(w); });
    if (ok(s)) {
      std::vector<std::uint8_t> b(net->serialized_size());
      artmap::SpanSink sink(b.data(), b.size());
      CHECK_TRUE(ok(net->export_weights(sink)));
      last_completed = b;
    }
    f.power_on();
    FlashImageStore boot(f);
    (void)boot.mount();
    std::unique_ptr<Net> restored(new Net());
    const Status l = boot.load([&](ImageReader& r, const ImageInfo& info) {
      return info.layout == kLayout ? restored->import_weights(r) : Status::kCorrupt;
    });
    if (last_completed.empty()) {
      CHECK_EQUAL(static_cast<int>(Status::kEmpty), static_cast<int>(l));
      continue;
    }
    CHECK_TRUE(ok(l));
    std::vector<std::uint8_t> b(restored->serialized_size());
    artmap::SpanSink sink(b.data(), b.size());
    CHECK_TRUE(ok(restored->export_weights(sink)));
    CHECK_TRUE(b == last_completed);
  }
}
