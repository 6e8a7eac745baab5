// A fake STM32F4 flash controller (register block + sectors 10 and 11) behind the Bus interface
// of drivers/stm32_flash: it enforces what RM0090 §3 says the hardware enforces, so the driver is
// tested against behaviour, not against a script.
//   KEYR: KEY1 then KEY2 clears CR.LOCK; any other sequence locks CR until reset().
//   CR:   ignored while locked; LOCK = 1 locks; SER + STRT erases sector SNB (10, 11 here; others
//         are recorded as a wrong erase) and sets BSY for busy_reads SR reads.
//   Memory writes: need PG (else PGSERR), PSIZE = x32 (else PGPERR), a word address (else
//         PGAERR) and an unprotected sector (else WRPERR); then cell &= value, BSY as above.
//   SR:   error bits and EOP are cleared by writing 1.
#pragma once

#include <cstdint>
#include <vector>

#include "stm32_flash/stm32_flash.hpp"

namespace ftskill::test {

class FakeFlashController {
 public:
  FakeFlashController() : memory_(2 * stm32::flash::kSectorSize, 0xFF) {}

  std::uint32_t read32(std::uint32_t address) {
    using namespace stm32::flash;
    if (address == kSr) {
      std::uint32_t sr = sr_;
      if (stuck_busy || busy_left_ > 0) sr |= kSrBsy;
      if (busy_left_ > 0) --busy_left_;
      ++sr_reads;
      return sr;
    }
    if (address == kCr) return cr_ | (locked_ ? kCrLock : 0u);
    if (in_memory(address)) {
      const std::uint32_t o = address - kPartitionBase;
      return memory_[o] | (memory_[o + 1] << 8) | (memory_[o + 2] << 16) | (static_cast<std::uint32_t>(memory_[o + 3]) << 24);
    }
    ++unknown_accesses;
    return 0;
  }

  void write32(std::uint32_t address, std::uint32_t v) {
    using namespace stm32::flash;
    if (address == kKeyr) {
      key_log.push_back(v);
      if (locked_out_) return;
      if (key_state_ == 0 && v == kKey1) {
        key_state_ = 1;
      } else if (key_state_ == 1 && v == kKey2) {
        key_state_ = 0;
        locked_ = refuse_unlock;
      } else {
        locked_out_ = true;  // wrong sequence: locked until reset
      }
      return;
    }
    if (address == kSr) {
      sr_ &= ~(v & (kSrErrors | kSrEop));
      return;
    }
    if (address == kCr) {
      if (locked_) return;
      if (v & kCrLock) {
        locked_ = true;
        cr_ = 0;
        return;
      }
      cr_ = v & ~kCrStrt;
      if ((v & kCrStrt) && (v & kCrSer)) start_erase((v & kCrSnbMask) >> kCrSnbShift);
      return;
    }
    if (in_memory(address)) {
      program_word(address, v);
      return;
    }
    ++unknown_accesses;
  }

  bool locked() const { return locked_; }
  std::uint8_t byte(std::uint32_t offset) const { return memory_[offset]; }
  void poke(std::uint32_t offset, std::uint8_t v) { memory_[offset] = v; }

  // Knobs and records.
  std::uint32_t busy_reads = 3;      // SR reads with BSY after each operation
  bool stuck_busy = false;
  bool refuse_unlock = false;        // the key sequence is right but LOCK stays set
  bool write_protect[2] = {false, false};
  std::vector<std::uint32_t> key_log;
  std::vector<std::uint32_t> erased_sectors;
  std::uint32_t wrong_erases = 0;
  std::uint32_t words_programmed = 0;
  std::uint32_t sr_reads = 0;
  std::uint32_t unknown_accesses = 0;

 private:
  static bool in_memory(std::uint32_t a) {
    return a >= stm32::flash::kPartitionBase && a < stm32::flash::kPartitionBase + 2 * stm32::flash::kSectorSize;
  }
  void start_erase(std::uint32_t sector) {
    using namespace stm32::flash;
    if (sector < kFirstSector || sector >= kFirstSector + kSectorCount) {
      ++wrong_erases;
      return;
    }
    if ((cr_ & kCrPsizeMask) != kCrPsizeX32) {
      sr_ |= kSrPgperr;
      return;
    }
    if (write_protect[sector - kFirstSector]) {
      sr_ |= kSrWrperr;
      return;
    }
    for (std::uint32_t i = 0; i < kSectorSize; ++i) memory_[(sector - kFirstSector) * kSectorSize + i] = 0xFF;
    erased_sectors.push_back(sector);
    busy_left_ = busy_reads;
  }
  void program_word(std::uint32_t address, std::uint32_t v) {
    using namespace stm32::flash;
    if (locked_ || (cr_ & kCrPg) == 0) {
      sr_ |= kSrPgserr;
      return;
    }
    if ((cr_ & kCrPsizeMask) != kCrPsizeX32) {
      sr_ |= kSrPgperr;
      return;
    }
    if (address % 4 != 0) {
      sr_ |= kSrPgaerr;
      return;
    }
    const std::uint32_t o = address - kPartitionBase;
    if (write_protect[o / kSectorSize]) {
      sr_ |= kSrWrperr;
      return;
    }
    for (int i = 0; i < 4; ++i) memory_[o + i] &= static_cast<std::uint8_t>(v >> (8 * i));
    ++words_programmed;
    busy_left_ = busy_reads;
  }

  std::vector<std::uint8_t> memory_;
  std::uint32_t sr_ = 0;
  std::uint32_t cr_ = 0;
  bool locked_ = true;
  bool locked_out_ = false;
  int key_state_ = 0;
  std::uint32_t busy_left_ = 0;
};

}  // namespace ftskill::test
