// ports/linux/sim/ram_storage.hpp — platform Storage in memory with NOR-flash semantics, for the
// simulation: every run starts from blank flash (erased 0xFF), so runs are reproducible. Host only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "platform/storage.hpp"

namespace ftskill::sim {

class RamStorage final : public Storage {
 public:
  RamStorage(std::size_t blocks, std::size_t block_size, std::size_t program_unit)
      : block_size_(block_size), program_unit_(program_unit), bytes_(blocks * block_size, kErasedByte) {}

  std::size_t size() const override { return bytes_.size(); }
  std::size_t block_size() const override { return block_size_; }
  std::size_t program_unit() const override { return program_unit_; }
  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override {
    if (offset > bytes_.size() || len > bytes_.size() - offset) return Status::kOutOfRange;
    if (len != 0) std::memcpy(out, bytes_.data() + offset, len);
    return Status::kOk;
  }
  Status erase(std::size_t block) override {
    if (block >= bytes_.size() / block_size_) return Status::kOutOfRange;
    std::memset(bytes_.data() + block * block_size_, kErasedByte, block_size_);
    return Status::kOk;
  }
  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override {
    if (offset % program_unit_ != 0 || len % program_unit_ != 0) return Status::kInvalidArgument;
    if (offset > bytes_.size() || len > bytes_.size() - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < len; ++i) bytes_[offset + i] &= data[i];  // bits only clear
    return Status::kOk;
  }

 private:
  std::size_t block_size_;
  std::size_t program_unit_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace ftskill::sim
