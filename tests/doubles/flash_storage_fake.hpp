// tests/doubles/flash_storage_fake.hpp — a Storage with real NOR-flash semantics and a power cut
// at a chosen step, for proving that images survive power loss.
//
// The semantics are platform/ram_flash.hpp's RamFlash (the one RAM flash of the project), which
// this fake wraps: erase(block) sets the block to 0xFF; program() ANDs the data into the bytes
// (new = old & data) and refuses misaligned offsets or lengths (kInvalidArgument) and ranges past
// the end (kOutOfRange). What it adds: every erase() and program() call is one "step", counted
// from 0. cut_power_at_step(k) makes step k fail half way: an erase leaves the first half of the
// block erased and the second half scrambled; a program leaves the first half of its bytes
// programmed and the rest ANDed with a scramble pattern (as a cell interrupted mid-write). That
// step and every later call (reads too) return kIoError until power_on().
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "platform/ram_flash.hpp"
#include "platform/storage.hpp"

namespace ftskill::test {

class FlashStorageFake final : public Storage {
 public:
  FlashStorageFake(std::size_t blocks, std::size_t block_size, std::size_t program_unit);

  std::size_t size() const override { return flash_.size(); }
  std::size_t block_size() const override { return flash_.block_size(); }
  std::size_t program_unit() const override { return flash_.program_unit(); }
  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override;
  Status erase(std::size_t block) override;
  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override;

  static constexpr std::size_t kNever = static_cast<std::size_t>(-1);
  void cut_power_at_step(std::size_t step) { cut_at_ = step; }
  void power_on() {
    powered_ = true;
    cut_at_ = kNever;
  }
  bool powered() const { return powered_; }
  std::size_t steps() const { return steps_; }  // erase + program calls so far
  std::size_t erases() const { return erases_; }
  std::size_t programs() const { return programs_; }
  void reset_counts() { steps_ = erases_ = programs_ = 0; }

  // Direct access for tests: the raw bytes, and a bit flip to corrupt a stored image.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  // Replaces the contents; b must be size() bytes (otherwise nothing changes).
  void set_bytes(const std::vector<std::uint8_t>& b);
  void flip_bit(std::size_t offset, int bit) { bytes_[offset] ^= static_cast<std::uint8_t>(1u << bit); }
  // A worn cell: program() reports success but this bit never clears (erase still sets it).
  void set_stuck_bit(std::size_t offset, int bit) {
    stuck_offset_ = offset;
    stuck_mask_ = static_cast<std::uint8_t>(1u << bit);
  }

 private:
  bool cut_now();
  std::vector<std::uint8_t> bytes_;  // before flash_, which works on them
  RamFlash flash_;
  std::size_t steps_ = 0, erases_ = 0, programs_ = 0;
  std::size_t cut_at_ = kNever;
  std::size_t stuck_offset_ = kNever;
  std::uint8_t stuck_mask_ = 0;
  bool powered_ = true;
};

}  // namespace ftskill::test
