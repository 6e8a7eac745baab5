// platform/storage.hpp — a partition of non-volatile memory with NOR-flash semantics.
//
// The partition is split into equal erase blocks. erase() sets every byte of a block to 0xFF;
// program() can only clear bits (new = old & data), so programming over programmed bytes without
// an erase yields the AND of both. A power cut during erase or program leaves the affected bytes
// in an unknown state: the caller's image format (CRC, two slots) must detect it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/status.hpp"

namespace ftskill {

class Storage {
 public:
  static constexpr std::uint8_t kErasedByte = 0xFF;

  virtual std::size_t size() const = 0;        // bytes in the partition
  virtual std::size_t block_size() const = 0;  // bytes per erase block; size() is a multiple
  virtual std::size_t program_unit() const = 0; // offsets and lengths of program() are multiples

  // Copy len bytes at offset into out. kOutOfRange past the end.
  virtual Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const = 0;
  // Erase one block (index, not offset). Bounded by the device's erase time.
  virtual Status erase(std::size_t block) = 0;
  // Program len bytes at offset (bits only clear). kInvalidArgument when misaligned.
  virtual Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) = 0;

 protected:
  ~Storage() = default;
};

}  // namespace ftskill
