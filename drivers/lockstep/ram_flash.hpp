// drivers/lockstep/ram_flash.hpp — a platform Storage in RAM with NOR-flash semantics and a
// geometry fixed at compile time: the flash of a board that has none to keep (the QEMU lockstep
// image, whose QEMU machine has no flash controller) and of the host simulation's board, so both
// persist the knowledge base through one implementation. Every run starts from blank flash
// (erased, 0xFF), so runs are reproducible.
//
//   lockstep::RamFlash<kBlocks, kBlockSize, kProgramUnit>   kBlocks x kBlockSize bytes
//   lockstep::BoardRamFlash = RamFlash<4, 16384, 4>         64 KiB: what the lockstep image and
//                                                           the simulation give the Application
//
// Semantics (platform/storage.hpp): erase(block) sets a block to 0xFF; program() only clears bits
// (new = old & data), offsets and lengths in multiples of kProgramUnit (else kInvalidArgument);
// anything past the end is kOutOfRange and changes nothing. No power-cut model: every call
// completes.
// Cost: read / program O(len), erase O(kBlockSize); memory kBlocks * kBlockSize bytes inside the
// object, no heap. Thread model: one caller. Board-capable.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "platform/storage.hpp"

namespace ftskill::lockstep {

template <std::size_t kBlocks, std::size_t kBlockSize, std::size_t kProgramUnit>
class RamFlash final : public Storage {
  static_assert(kBlocks > 0 && kBlockSize > 0 && kProgramUnit > 0, "RamFlash: empty geometry");
  static_assert(kBlockSize % kProgramUnit == 0, "RamFlash: a block is a whole number of program units");

 public:
  static constexpr std::size_t kSize = kBlocks * kBlockSize;

  RamFlash() { std::memset(bytes_, kErasedByte, kSize); }
  RamFlash(const RamFlash&) = delete;
  RamFlash& operator=(const RamFlash&) = delete;

  std::size_t size() const override { return kSize; }
  std::size_t block_size() const override { return kBlockSize; }
  std::size_t program_unit() const override { return kProgramUnit; }

  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override {
    if (offset > kSize || len > kSize - offset) return Status::kOutOfRange;
    if (len != 0) std::memcpy(out, bytes_ + offset, len);
    return Status::kOk;
  }
  Status erase(std::size_t block) override {
    if (block >= kBlocks) return Status::kOutOfRange;
    std::memset(bytes_ + block * kBlockSize, kErasedByte, kBlockSize);
    ++erases_;
    return Status::kOk;
  }
  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override {
    if (offset % kProgramUnit != 0 || len % kProgramUnit != 0) return Status::kInvalidArgument;
    if (offset > kSize || len > kSize - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < len; ++i) bytes_[offset + i] &= data[i];  // bits only clear
    return Status::kOk;
  }

  // Erases since construction (a save erases one slot), for reports and tests.
  std::uint32_t erases() const { return erases_; }

 private:
  std::uint8_t bytes_[kSize];
  std::uint32_t erases_ = 0;
};

using BoardRamFlash = RamFlash<4, 16384, 4>;

}  // namespace ftskill::lockstep
