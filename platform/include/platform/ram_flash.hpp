// platform/ram_flash.hpp — the Storage contract (platform/storage.hpp) kept in RAM: NOR-flash
// semantics over a byte array, for boards and builds that have no flash to keep (the lockstep
// board of the QEMU image and of the host simulation, ports/lockstep_board) and for the tests'
// flash fake (tests/doubles/flash_storage_fake, which wraps it and adds power cuts). One class, so
// every RAM flash of the project behaves the same.
//
//   RamFlash flash(bytes, blocks, block_size, program_unit);
//     over an array the owner provides (blocks x block_size bytes, declared before the RamFlash
//     and outliving it: a static array on the board, a vector on the host); erases it all (0xFF).
//
// Semantics: erase(block) sets a block to 0xFF; program() only clears bits (new = old & data),
// offsets and lengths in multiples of program_unit (else kInvalidArgument, checked first);
// anything past the end is kOutOfRange. A refused call changes nothing. No power-cut model: every
// call completes. check_erase() and check_program() answer what erase() / program() would refuse,
// without doing it (for a wrapper that must decide before it acts).
// Invalid geometry (zero sizes, a block that is not a whole number of program units) is a broken
// contract (FTSKILL_EXPECT is not available here: the constructor then leaves the flash empty,
// size() 0, and refuses every access with kOutOfRange).
// Cost: read / program O(len), erase O(block_size), construction O(size); no allocation.
// Thread model: one caller.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/storage.hpp"

namespace ftskill {

class RamFlash final : public Storage {
 public:
  RamFlash(std::uint8_t* bytes, std::size_t blocks, std::size_t block_size, std::size_t program_unit)
      : bytes_(bytes),
        blocks_(valid(blocks, block_size, program_unit) ? blocks : 0),
        block_size_(block_size == 0 ? 1 : block_size),
        program_unit_(program_unit == 0 ? 1 : program_unit) {
    for (std::size_t i = 0; i < size(); ++i) bytes_[i] = kErasedByte;
  }
  RamFlash(const RamFlash&) = delete;
  RamFlash& operator=(const RamFlash&) = delete;

  std::size_t size() const override { return blocks_ * block_size_; }
  std::size_t block_size() const override { return block_size_; }
  std::size_t program_unit() const override { return program_unit_; }

  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override {
    if (offset > size() || len > size() - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < len; ++i) out[i] = bytes_[offset + i];
    return Status::kOk;
  }
  Status erase(std::size_t block) override {
    const Status s = check_erase(block);
    if (!ok(s)) return s;
    for (std::size_t i = 0; i < block_size_; ++i) bytes_[block * block_size_ + i] = kErasedByte;
    ++erases_;
    return Status::kOk;
  }
  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override {
    const Status s = check_program(offset, len);
    if (!ok(s)) return s;
    for (std::size_t i = 0; i < len; ++i) bytes_[offset + i] &= data[i];  // bits only clear
    return Status::kOk;
  }

  Status check_erase(std::size_t block) const { return block < blocks_ ? Status::kOk : Status::kOutOfRange; }
  Status check_program(std::size_t offset, std::size_t len) const {
    if (offset % program_unit_ != 0 || len % program_unit_ != 0) return Status::kInvalidArgument;
    if (offset > size() || len > size() - offset) return Status::kOutOfRange;
    return Status::kOk;
  }

  // Erases since construction (a save erases one slot), for reports and tests.
  std::uint32_t erases() const { return erases_; }
  // The bytes themselves, for a wrapper that models what the contract leaves unknown (a power
  // cut's half-written cells) and for tests. size() bytes.
  std::uint8_t* bytes() { return bytes_; }
  const std::uint8_t* bytes() const { return bytes_; }

 private:
  static constexpr bool valid(std::size_t blocks, std::size_t block_size, std::size_t program_unit) {
    return blocks > 0 && block_size > 0 && program_unit > 0 && block_size % program_unit == 0;
  }

  std::uint8_t* bytes_;
  std::size_t blocks_;
  std::size_t block_size_;
  std::size_t program_unit_;
  std::uint32_t erases_ = 0;
};

}  // namespace ftskill
