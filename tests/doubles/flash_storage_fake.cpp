#include "flash_storage_fake.hpp"

namespace ftskill::test {

namespace {
// Deterministic "unknown" content of an interrupted cell.
std::uint8_t scramble(std::size_t offset) { return static_cast<std::uint8_t>((offset * 0x9Du) ^ 0x5Au); }
}  // namespace

FlashStorageFake::FlashStorageFake(std::size_t blocks, std::size_t block_size, std::size_t program_unit)
    : bytes_(blocks * block_size, kErasedByte), block_size_(block_size), program_unit_(program_unit) {}

bool FlashStorageFake::cut_now() {
  const bool cut = steps_ == cut_at_;
  ++steps_;
  if (cut) powered_ = false;
  return cut;
}

Status FlashStorageFake::read(std::size_t offset, std::uint8_t* out, std::size_t len) const {
  if (!powered_) return Status::kIoError;
  if (offset > bytes_.size() || len > bytes_.size() - offset) return Status::kOutOfRange;
  for (std::size_t i = 0; i < len; ++i) out[i] = bytes_[offset + i];
  return Status::kOk;
}

Status FlashStorageFake::erase(std::size_t block) {
  if (!powered_) return Status::kIoError;
  if (block >= bytes_.size() / block_size_) return Status::kOutOfRange;
  ++erases_;
  const std::size_t base = block * block_size_;
  if (cut_now()) {
    for (std::size_t i = 0; i < block_size_; ++i) {
      bytes_[base + i] = i < block_size_ / 2 ? kErasedByte : static_cast<std::uint8_t>(bytes_[base + i] | scramble(base + i));
    }
    return Status::kIoError;
  }
  for (std::size_t i = 0; i < block_size_; ++i) bytes_[base + i] = kErasedByte;
  return Status::kOk;
}

Status FlashStorageFake::program(std::size_t offset, const std::uint8_t* data, std::size_t len) {
  if (!powered_) return Status::kIoError;
  if (offset % program_unit_ != 0 || len % program_unit_ != 0) return Status::kInvalidArgument;
  if (offset > bytes_.size() || len > bytes_.size() - offset) return Status::kOutOfRange;
  ++programs_;
  if (cut_now()) {
    for (std::size_t i = 0; i < len; ++i) {
      const std::uint8_t v = i < len / 2 ? data[i] : static_cast<std::uint8_t>(data[i] | scramble(offset + i));
      bytes_[offset + i] &= v;
    }
    return Status::kIoError;
  }
  for (std::size_t i = 0; i < len; ++i) {
    const bool stuck = offset + i == stuck_offset_;
    bytes_[offset + i] = static_cast<std::uint8_t>((bytes_[offset + i] & data[i]) | (stuck ? stuck_mask_ : 0u));
  }
  return Status::kOk;
}

}  // namespace ftskill::test
