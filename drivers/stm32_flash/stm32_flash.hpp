// drivers/stm32_flash/stm32_flash.hpp — the STM32F405 flash controller as platform Storage over
// sectors 10 and 11 (2 x 128 KB at 0x080C0000 and 0x080E0000, RM0090 Table 5): the two slots of
// firmware/persist. Facts: RM0090 §3, DS8626, CMSIS (docs/datasheet-facts.md, "Flash sectors, programming and erase").
//
//   size() 256 KB, block_size() 128 KB (block 0 = sector 10, block 1 = sector 11),
//   program_unit() 4 (PSIZE = x32, the parallelism allowed at 2.7-3.6 V without Vpp).
//
// Each erase()/program() unlocks the controller (KEYR 0x45670123 then 0xCDEF89AB), clears stale
// error flags, runs the operation as RM0090 §3.6 orders it, checks SR, and locks it again
// (CR.LOCK), so a stray write between operations cannot program anything.
//   erase:    wait !BSY; CR = PSIZE x32 | SER | SNB; CR |= STRT; wait !BSY; check; CR = 0
//   program:  wait !BSY; CR = PSIZE x32 | PG; per word: 32-bit write to the address, wait !BSY,
//             check; CR = 0
// Errors: any of WRPERR, PGAERR, PGPERR, PGSERR, OPERR set after an operation -> the flags are
// cleared (write 1), counted in errors(), and kIoError; the controller still locked after the
// key sequence -> kIoError (a wrong sequence locks it until reset); BSY still set after
// busy_poll_limit polls -> kTimeout; misaligned program -> kInvalidArgument; past the end ->
// kOutOfRange. Reads are memory-mapped 32-bit loads.
//
// Bus: the register and memory access, a type with
//   std::uint32_t read32(std::uint32_t address);  void write32(std::uint32_t address, std::uint32_t v);
// MmioBus (below) on the board; a fake register block in the tests. Cost: erase blocks for the
// sector erase time (DS8626: 1 s typical, 2 s maximum for 128 KB at x32; docs/datasheet-facts.md, "Flash sectors, programming and erase"; run from RAM or accept the stall);
// program: one bus write and a BSY poll a word. Flash reads stall while an operation runs (one
// bank: instruction fetches too): on the board call these outside the control loop, with the
// watchdog timeout above the erase time (the core cannot kick it while stalled).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/bytes.hpp"
#include "platform/storage.hpp"
#include "stm32f405_map/stm32f405_map.hpp"

namespace ftskill::stm32 {

namespace flash {
constexpr std::uint32_t kRegBase = stm32f405::kFlashIfBase;
constexpr std::uint32_t kAcr = kRegBase + 0x00;
constexpr std::uint32_t kKeyr = kRegBase + 0x04;
constexpr std::uint32_t kOptkeyr = kRegBase + 0x08;
constexpr std::uint32_t kSr = kRegBase + 0x0C;
constexpr std::uint32_t kCr = kRegBase + 0x10;
constexpr std::uint32_t kKey1 = 0x45670123u;
constexpr std::uint32_t kKey2 = 0xCDEF89ABu;
// CR
constexpr std::uint32_t kCrPg = 1u << 0;
constexpr std::uint32_t kCrSer = 1u << 1;
constexpr std::uint32_t kCrMer = 1u << 2;
constexpr int kCrSnbShift = 3;
constexpr std::uint32_t kCrSnbMask = 0xFu << kCrSnbShift;
constexpr std::uint32_t kCrPsizeX32 = 2u << 8;
constexpr std::uint32_t kCrPsizeMask = 3u << 8;
constexpr std::uint32_t kCrStrt = 1u << 16;
constexpr std::uint32_t kCrLock = 1u << 31;
// SR
constexpr std::uint32_t kSrEop = 1u << 0;
constexpr std::uint32_t kSrOperr = 1u << 1;
constexpr std::uint32_t kSrWrperr = 1u << 4;
constexpr std::uint32_t kSrPgaerr = 1u << 5;
constexpr std::uint32_t kSrPgperr = 1u << 6;
constexpr std::uint32_t kSrPgserr = 1u << 7;
constexpr std::uint32_t kSrBsy = 1u << 16;
constexpr std::uint32_t kSrErrors = kSrOperr | kSrWrperr | kSrPgaerr | kSrPgperr | kSrPgserr;
// The storage partition: sectors 10 and 11.
constexpr std::uint32_t kFirstSector = 10;
constexpr std::uint32_t kSectorCount = 2;
constexpr std::uint32_t kSectorSize = 128u * 1024u;
constexpr std::uint32_t kPartitionBase = 0x080C0000u;
}  // namespace flash

// Memory-mapped access on the board.
struct MmioBus {
  std::uint32_t read32(std::uint32_t address) const { return *reinterpret_cast<volatile const std::uint32_t*>(address); }
  void write32(std::uint32_t address, std::uint32_t v) const { *reinterpret_cast<volatile std::uint32_t*>(address) = v; }
};

template <typename Bus>
class Stm32Flash final : public Storage {
 public:
  explicit Stm32Flash(Bus& bus, std::uint32_t busy_poll_limit = 50'000'000u) : bus_(bus), poll_limit_(busy_poll_limit) {}

  std::size_t size() const override { return flash::kSectorCount * flash::kSectorSize; }
  std::size_t block_size() const override { return flash::kSectorSize; }
  std::size_t program_unit() const override { return 4; }

  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override {
    if (offset > size() || len > size() - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < len;) {
      const std::size_t at = offset + i;
      const std::uint32_t word = bus_.read32(flash::kPartitionBase + static_cast<std::uint32_t>(at & ~std::size_t{3}));
      for (std::size_t b = at & 3u; b < 4 && i < len; ++b, ++i) out[i] = static_cast<std::uint8_t>(word >> (8 * b));
    }
    return Status::kOk;
  }

  Status erase(std::size_t block) override {
    if (block >= flash::kSectorCount) return Status::kOutOfRange;
    Status s = begin();
    if (!ok(s)) return s;
    const std::uint32_t snb = (flash::kFirstSector + static_cast<std::uint32_t>(block)) << flash::kCrSnbShift;
    bus_.write32(flash::kCr, flash::kCrPsizeX32 | flash::kCrSer | snb);
    bus_.write32(flash::kCr, flash::kCrPsizeX32 | flash::kCrSer | snb | flash::kCrStrt);
    s = finish_operation();
    return end(s);
  }

  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override {
    if (offset % 4 != 0 || len % 4 != 0) return Status::kInvalidArgument;
    if (offset > size() || len > size() - offset) return Status::kOutOfRange;
    Status s = begin();
    if (!ok(s)) return s;
    bus_.write32(flash::kCr, flash::kCrPsizeX32 | flash::kCrPg);
    for (std::size_t i = 0; i < len && ok(s); i += 4) {
      bus_.write32(flash::kPartitionBase + static_cast<std::uint32_t>(offset + i), get_le32(data + i));
      s = finish_operation();
    }
    return end(s);
  }

  std::uint32_t errors() const { return errors_; }       // operations that ended with an SR error flag
  std::uint32_t last_error_flags() const { return last_flags_; }
  std::uint32_t timeouts() const { return timeouts_; }

 private:
  Status wait_idle() {
    for (std::uint32_t n = 0; n < poll_limit_; ++n) {
      if ((bus_.read32(flash::kSr) & flash::kSrBsy) == 0) return Status::kOk;
    }
    ++timeouts_;
    return Status::kTimeout;
  }
  // Wait for the controller, unlock it, clear stale flags.
  Status begin() {
    Status s = wait_idle();
    if (!ok(s)) return s;
    if ((bus_.read32(flash::kCr) & flash::kCrLock) != 0) {
      bus_.write32(flash::kKeyr, flash::kKey1);
      bus_.write32(flash::kKeyr, flash::kKey2);
      if ((bus_.read32(flash::kCr) & flash::kCrLock) != 0) return Status::kIoError;
    }
    bus_.write32(flash::kSr, flash::kSrErrors | flash::kSrEop);
    return Status::kOk;
  }
  Status finish_operation() {
    const Status s = wait_idle();
    if (!ok(s)) return s;
    const std::uint32_t sr = bus_.read32(flash::kSr);
    if ((sr & flash::kSrErrors) != 0) {
      last_flags_ = sr & flash::kSrErrors;
      bus_.write32(flash::kSr, last_flags_);  // cleared by writing 1
      ++errors_;
      return Status::kIoError;
    }
    return Status::kOk;
  }
  // Leave the controller idle and locked whatever happened.
  Status end(Status s) {
    bus_.write32(flash::kCr, 0);
    bus_.write32(flash::kCr, flash::kCrLock);
    return s;
  }

  Bus& bus_;
  std::uint32_t poll_limit_;
  std::uint32_t errors_ = 0;
  std::uint32_t last_flags_ = 0;
  std::uint32_t timeouts_ = 0;
};

}  // namespace ftskill::stm32
