// The STM32F4 flash driver against a fake controller that enforces the RM0090 rules.
#include <cstdint>
#include <vector>

#include "fake_flash_controller.hpp"
#include "persist/persist.hpp"
#include "stm32_flash/stm32_flash.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::stm32;
using ftskill::test::FakeFlashController;

TEST_GROUP(Stm32Flash) {
  FakeFlashController hw;
  Stm32Flash<FakeFlashController> flash{hw, 1000};
};

TEST(Stm32Flash, GeometryIsSectorsTenAndElevenWithWordProgramming) {
  CHECK_EQUAL(256u * 1024u, flash.size());
  CHECK_EQUAL(128u * 1024u, flash.block_size());
  CHECK_EQUAL(4u, flash.program_unit());
}

TEST(Stm32Flash, ProgramUnlocksWithBothKeysWritesWordsAndLocksAgain) {
  const std::uint8_t d[8] = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
  CHECK_TRUE(ok(flash.program(16, d, 8)));
  CHECK_EQUAL(2u, hw.key_log.size());
  CHECK_EQUAL(flash::kKey1, hw.key_log[0]);
  CHECK_EQUAL(flash::kKey2, hw.key_log[1]);
  CHECK_TRUE(hw.locked());
  CHECK_EQUAL(2u, hw.words_programmed);
  for (int i = 0; i < 8; ++i) CHECK_EQUAL(d[i], hw.byte(16 + static_cast<std::uint32_t>(i)));
  std::uint8_t back[8];
  CHECK_TRUE(ok(flash.read(16, back, 8)));
  MEMCMP_EQUAL(d, back, 8);
  CHECK_EQUAL(0u, hw.unknown_accesses);
}

TEST(Stm32Flash, ProgrammingOnlyClearsBits) {
  const std::uint8_t a[4] = {0xF0, 0xFF, 0x0F, 0xFF};
  const std::uint8_t b[4] = {0x3C, 0x00, 0xFF, 0xFF};
  CHECK_TRUE(ok(flash.program(0, a, 4)));
  CHECK_TRUE(ok(flash.program(0, b, 4)));
  CHECK_EQUAL(0x30, hw.byte(0));
  CHECK_EQUAL(0x00, hw.byte(1));
  CHECK_EQUAL(0x0F, hw.byte(2));
}

TEST(Stm32Flash, EraseTargetsTheBlocksSectorOnly) {
  const std::uint8_t d[4] = {0, 0, 0, 0};
  CHECK_TRUE(ok(flash.program(0, d, 4)));
  CHECK_TRUE(ok(flash.program(128 * 1024, d, 4)));
  CHECK_TRUE(ok(flash.erase(1)));
  CHECK_EQUAL(1u, hw.erased_sectors.size());
  CHECK_EQUAL(11u, hw.erased_sectors[0]);
  CHECK_EQUAL(0xFF, hw.byte(128 * 1024));
  CHECK_EQUAL(0x00, hw.byte(0));  // sector 10 untouched
  CHECK_TRUE(ok(flash.erase(0)));
  CHECK_EQUAL(10u, hw.erased_sectors[1]);
  CHECK_EQUAL(0xFF, hw.byte(0));
  CHECK_EQUAL(0u, hw.wrong_erases);
  CHECK_TRUE(hw.locked());
  CHECK_EQUAL(static_cast<int>(Status::kOutOfRange), static_cast<int>(flash.erase(2)));
}

TEST(Stm32Flash, WaitsForBusyBeforeCheckingTheResult) {
  hw.busy_reads = 50;
  const std::uint8_t d[4] = {1, 2, 3, 4};
  CHECK_TRUE(ok(flash.program(0, d, 4)));
  CHECK_TRUE(hw.sr_reads > 50);
}

TEST(Stm32Flash, WriteProtectedSectorReportsAndClearsTheErrorFlag) {
  hw.write_protect[0] = true;
  const std::uint8_t d[4] = {0, 0, 0, 0};
  CHECK_EQUAL(static_cast<int>(Status::kIoError), static_cast<int>(flash.program(0, d, 4)));
  CHECK_EQUAL(1u, flash.errors());
  CHECK_EQUAL(flash::kSrWrperr, flash.last_error_flags());
  CHECK_EQUAL(0u, hw.read32(flash::kSr) & flash::kSrErrors);  // cleared
  CHECK_TRUE(hw.locked());
  CHECK_EQUAL(static_cast<int>(Status::kIoError), static_cast<int>(flash.erase(0)));
  CHECK_EQUAL(2u, flash.errors());
  // The other sector still works.
  CHECK_TRUE(ok(flash.program(128 * 1024, d, 4)));
}

TEST(Stm32Flash, StuckBusyTimesOut) {
  hw.stuck_busy = true;
  const std::uint8_t d[4] = {0, 0, 0, 0};
  CHECK_EQUAL(static_cast<int>(Status::kTimeout), static_cast<int>(flash.program(0, d, 4)));
  CHECK_EQUAL(1u, flash.timeouts());
  CHECK_EQUAL(0u, hw.words_programmed);
}

TEST(Stm32Flash, ControllerThatStaysLockedIsAnIoError) {
  hw.refuse_unlock = true;
  const std::uint8_t d[4] = {0, 0, 0, 0};
  CHECK_EQUAL(static_cast<int>(Status::kIoError), static_cast<int>(flash.program(0, d, 4)));
  CHECK_EQUAL(0u, hw.words_programmed);
}

TEST(Stm32Flash, MisalignedOrOutOfRangeProgramTouchesNothing) {
  const std::uint8_t d[8] = {};
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(flash.program(2, d, 4)));
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(flash.program(0, d, 6)));
  CHECK_EQUAL(static_cast<int>(Status::kOutOfRange), static_cast<int>(flash.program(256 * 1024 - 4, d, 8)));
  CHECK_EQUAL(0u, hw.key_log.size());
}

TEST(Stm32Flash, ReadsBytesAtAnyOffset) {
  for (std::uint32_t i = 0; i < 16; ++i) hw.poke(100 + i, static_cast<std::uint8_t>(i * 7));
  std::uint8_t out[9];
  CHECK_TRUE(ok(flash.read(103, out, 9)));
  for (std::uint32_t i = 0; i < 9; ++i) CHECK_EQUAL(static_cast<std::uint8_t>((i + 3) * 7), out[i]);
  CHECK_EQUAL(static_cast<int>(Status::kOutOfRange), static_cast<int>(flash.read(256 * 1024 - 2, out, 4)));
}

TEST(Stm32Flash, FlashImageStoreRunsOverTheDriver) {
  persist::FlashImageStore store(flash);
  CHECK_EQUAL(static_cast<int>(Status::kEmpty), static_cast<int>(store.mount()));
  std::vector<std::uint8_t> payload(1000);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 13);
  auto save = [&](std::uint8_t salt) {
    payload[0] = salt;
    return store.save(3, [&](persist::ImageWriter& w) { return w.write(payload.data(), payload.size()); });
  };
  CHECK_TRUE(ok(save(1)));
  CHECK_TRUE(ok(save(2)));
  CHECK_TRUE(std::vector<std::uint32_t>({10u, 11u}) == hw.erased_sectors);
  persist::FlashImageStore boot(flash);
  CHECK_TRUE(ok(boot.mount()));
  std::vector<std::uint8_t> back;
  CHECK_TRUE(ok(boot.load([&](persist::ImageReader& r, const persist::ImageInfo& info) {
    back.resize(info.length);
    return r.read(back.data(), back.size());
  })));
  CHECK_EQUAL(2, back[0]);
  CHECK_TRUE(back == payload);
}
