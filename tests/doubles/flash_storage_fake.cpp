#include "flash_storage_fake.hpp"

#include <algorithm>

namespace ftskill::test {

namespace {
// Deterministic "unknown" content of an interrupted cell.
std::uint8_t scramble(std::size_t offset) { return static_cast<std::uint8_t>((offset * 0x9Du) ^ 0x5Au); }
}  // namespace

FlashStorageFake::FlashStorageFake(std::size_t blocks, std::size_t block_size, std::size_t program_unit)
    : bytes_(blocks * block_size, kErasedByte), flash_(bytes_.data(), blocks, block_size, program_unit) {}

void FlashStorageFake::set_bytes(const std::vector<std::uint8_t>& b) {
  if (b.size() == bytes_.size()) std::copy(b.begin(), b.end(), bytes_.begin());
}

bool FlashStorageFake::cut_now() {
  const bool cut = steps_ == cut_at_;
  ++steps_;
  if (cut) powered_ = false;
  return cut;
}

Status FlashStorageFake::read(std::size_t offset, std::uint8_t* out, std::size_t len) const {
  if (!powered_) return Status::kIoError;
  return flash_.read(offset, out, len);
}

Status FlashStorageFake::erase(std::size_t block) {
  if (!powered_) return Status::kIoError;
  const Status valid = flash_.check_erase(block);
  if (!ok(valid)) return valid;
  ++erases_;
  if (cut_now()) {
    const std::size_t size = flash_.block_size(), base = block * size;
    for (std::size_t i = 0; i < size; ++i) {
      bytes_[base + i] = i < size / 2 ? kErasedByte : static_cast<std::uint8_t>(bytes_[base + i] | scramble(base + i));
    }
    return Status::kIoError;
  }
  return flash_.erase(block);
}

Status FlashStorageFake::program(std::size_t offset, const std::uint8_t* data, std::size_t len) {
  if (!powered_) return Status::kIoError;
  const Status valid = flash_.check_program(offset, len);
  if (!ok(valid)) return valid;
  ++programs_;
  if (cut_now()) {
    for (std::size_t i = 0; i < len; ++i) {
      const std::uint8_t v = i < len / 2 ? data[i] : static_cast<std::uint8_t>(data[i] | scramble(offset + i));
      bytes_[offset + i] &= v;
    }
    return Status::kIoError;
  }
  const Status s = flash_.program(offset, data, len);
  if (ok(s) && stuck_offset_ >= offset && stuck_offset_ - offset < len) bytes_[stuck_offset_] |= stuck_mask_;
  return s;
}

}  // namespace ftskill::test
