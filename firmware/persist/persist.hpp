// firmware/persist/persist.hpp — a versioned image in flash that survives power loss: the
// knowledge base, the ARTMAP weights and counters (whatever bytes the caller serialises).
//
// HOW IT WORKS
//   The Storage partition (platform/storage.hpp: erase to 0xFF, program only clears bits) is
//   split into two slots of equal size, each a whole number of erase blocks. A slot holds
//     offset  0  u32 magic 0x4B545346 ("FSTK")        offset 16  u32 CRC-32 (below)
//             4  u16 format version (kImageVersion)          20  u32 reserved, left erased
//             6  u16 layout id (the caller's payload)        24  u32 reserved, left erased
//             8  u32 sequence number                         28  u32 commit mark 0x214D4D43
//            12  u32 payload length in bytes                 32  payload
//   all little-endian. The CRC is firmware/core's CRC-32 (ISO-HDLC) over the payload followed by
//   header bytes 0..15. save() writes the slot that is NOT current: erase it, program the payload,
//   program header bytes 0..27, read the whole image back and check the CRC, and only then
//   program the commit mark. mount() takes, of the slots whose magic, version, commit mark,
//   length and CRC are right, the one with the newest sequence number (serial-number order, so
//   it wraps). A power cut at any step of a save leaves the current slot untouched and the other
//   slot without a valid commit: the previous image is loaded. The tests cut power at every
//   erase and program step (tests/firmware/persist).
//
// USE
//   FlashImageStore store(storage);
//   (void)store.mount();                                  // at boot; kEmpty on blank flash
//   store.save(kMyLayout, [&](ImageWriter& w) { return net.export_weights(w); });
//   store.load([&](ImageReader& r, const ImageInfo& info) { return net.import_weights(r); });
//   The serialiser writes bytes with w.write(p, n) (any number of calls); the deserialiser reads
//   them back in order with r.read(p, n) and should check info.layout first.
//
// BOUNDS AND COST
//   Payload at most slot_size - 32 bytes (kFull beyond, nothing becomes current). save(): the
//   erase time of one slot (STM32F4: about 1-2 s per 128 KB sector, blocking) plus O(length) to
//   program and verify; mount(): O(length) CRC per slot; load(): O(length). Program units of
//   1, 2 or 4 bytes (kNotSupported otherwise). 64 B of buffer on the stack. Not re-entrant.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "platform/status.hpp"
#include "platform/storage.hpp"

namespace ftskill::persist {

constexpr std::uint32_t kImageMagic = 0x4B545346u;  // bytes "FSTK"
constexpr std::uint16_t kImageVersion = 1;
constexpr std::uint32_t kCommitMark = 0x214D4D43u;  // bytes "CMM!"
constexpr std::size_t kHeaderSize = 32;
constexpr std::size_t kCommitOffset = 28;
constexpr std::uint8_t kNoSlot = 0xFF;

struct ImageInfo {
  std::uint8_t slot = kNoSlot;
  std::uint16_t layout = 0;
  std::uint32_t sequence = 0;
  std::uint32_t length = 0;
  std::uint32_t crc = 0;
};

struct StoreCounters {
  std::uint32_t saves = 0;            // completed saves
  std::uint32_t save_failures = 0;    // saves that returned an error (nothing became current)
  std::uint32_t verify_failures = 0;  // read-back CRC mismatches during save
  std::uint32_t invalid_slots = 0;    // slots rejected by the last mount()
};

// The sink a serialiser writes to during save(). Buffers to the program unit; the first error
// sticks and is what save() returns.
class ImageWriter {
 public:
  ImageWriter(Storage& storage, std::size_t base, std::size_t capacity)
      : storage_(storage), base_(base), capacity_(capacity) {}

  // Append n bytes. kFull past the slot (nothing more is written), or the Storage's error.
  Status write(const std::uint8_t* data, std::size_t n) {
    if (!ok(status_)) return status_;
    if (n > capacity_ - length_) {
      status_ = Status::kFull;
      return status_;
    }
    crc_ = crc32_update(crc_, data, n);
    for (std::size_t i = 0; i < n; ++i) {
      buffer_[fill_++] = data[i];
      if (fill_ == sizeof buffer_) {
        status_ = flush_buffer();
        if (!ok(status_)) return status_;
      }
    }
    length_ += n;
    return Status::kOk;
  }
  std::size_t length() const { return length_; }

 private:
  friend class FlashImageStore;
  Status finish() {
    if (ok(status_) && fill_ > 0) {
      const std::size_t unit = storage_.program_unit();
      while (fill_ % unit != 0) buffer_[fill_++] = Storage::kErasedByte;  // programming 0xFF is a no-op
      status_ = flush_buffer();
    }
    return status_;
  }
  Status flush_buffer() {
    const Status s = storage_.program(base_ + kHeaderSize + written_, buffer_, fill_);
    written_ += fill_;
    fill_ = 0;
    return s;
  }

  Storage& storage_;
  std::size_t base_;
  std::size_t capacity_;
  std::size_t length_ = 0;
  std::size_t written_ = 0;
  std::size_t fill_ = 0;
  std::uint32_t crc_ = 0xFFFFFFFFu;
  Status status_ = Status::kOk;
  std::uint8_t buffer_[64];
};

// The source a deserialiser reads from during load(): the payload, in order.
class ImageReader {
 public:
  ImageReader(const Storage& storage, std::size_t base, std::size_t length)
      : storage_(storage), base_(base), length_(length) {}
  // Read n bytes. kCorrupt past the end of the payload, or the Storage's error.
  Status read(std::uint8_t* out, std::size_t n) {
    if (n > length_ - pos_) return Status::kCorrupt;
    const Status s = storage_.read(base_ + kHeaderSize + pos_, out, n);
    if (ok(s)) pos_ += n;
    return s;
  }
  std::size_t remaining() const { return length_ - pos_; }

 private:
  const Storage& storage_;
  std::size_t base_;
  std::size_t length_;
  std::size_t pos_ = 0;
};

class FlashImageStore {
 public:
  explicit FlashImageStore(Storage& storage) : storage_(storage) {}

  // Scan both slots and make the newest valid one current. kOk, kEmpty (no valid image),
  // kNotSupported (geometry: fewer than 2 blocks, an odd block count, or a program unit other
  // than 1, 2, 4), or a Storage read error.
  Status mount() {
    mounted_ = false;
    current_ = ImageInfo{};
    counters_.invalid_slots = 0;
    const Status g = check_geometry();
    if (!ok(g)) return g;
    for (std::uint8_t slot = 0; slot < 2; ++slot) {
      ImageInfo info;
      const Status s = inspect(slot, info);
      if (s == Status::kIoError || s == Status::kOutOfRange) return s;
      if (!ok(s)) {
        if (s != Status::kEmpty) ++counters_.invalid_slots;
        continue;
      }
      if (current_.slot == kNoSlot || static_cast<std::int32_t>(info.sequence - current_.sequence) > 0) current_ = info;
    }
    mounted_ = true;
    return current_.slot == kNoSlot ? Status::kEmpty : Status::kOk;
  }

  bool has_image() const { return current_.slot != kNoSlot; }
  const ImageInfo& current() const { return current_; }
  const StoreCounters& counters() const { return counters_; }
  std::size_t slot_size() const { return storage_.size() / 2; }
  std::size_t max_payload() const { return slot_size() - kHeaderSize; }

  // Write a new image with the bytes serialise(ImageWriter&) produces (it returns a Status; a
  // non-ok one aborts the save). On kOk the new image is current; on any error the previous one
  // stays current and loadable. kRefused before a mount() that read both slots (a save then
  // could overwrite the newest image). Other errors: the serialiser's, kFull (payload too big), kCorrupt
  // (read-back mismatch), the Storage's (kIoError, kTimeout ...), kNotSupported (geometry).
  template <typename Serialise>
  Status save(std::uint16_t layout, Serialise&& serialise) {
    const Status s = save_impl(layout, serialise);
    if (ok(s)) {
      ++counters_.saves;
    } else {
      ++counters_.save_failures;
    }
    return s;
  }

  // Call deserialise(ImageReader&, const ImageInfo&) on the current image after checking its CRC
  // again. kEmpty without an image, kCorrupt when the slot no longer verifies, else what
  // deserialise returns.
  template <typename Deserialise>
  Status load(Deserialise&& deserialise) const {
    if (current_.slot == kNoSlot) return Status::kEmpty;
    ImageInfo again;
    const Status s = inspect(current_.slot, again);
    if (!ok(s)) return s == Status::kEmpty ? Status::kCorrupt : s;
    if (again.sequence != current_.sequence || again.crc != current_.crc) return Status::kCorrupt;
    ImageReader reader(storage_, base(current_.slot), current_.length);
    return deserialise(reader, static_cast<const ImageInfo&>(current_));
  }

 private:
  Status check_geometry() const {
    const std::size_t unit = storage_.program_unit();
    const std::size_t blocks = storage_.block_size() == 0 ? 0 : storage_.size() / storage_.block_size();
    if (blocks < 2 || blocks % 2 != 0 || !(unit == 1 || unit == 2 || unit == 4)) return Status::kNotSupported;
    return Status::kOk;
  }
  std::size_t base(std::uint8_t slot) const { return slot * slot_size(); }

  // kOk with info for a valid committed image; kEmpty for an erased header; kCorrupt otherwise.
  Status inspect(std::uint8_t slot, ImageInfo& info) const {
    std::uint8_t h[kHeaderSize];
    Status s = storage_.read(base(slot), h, sizeof h);
    if (!ok(s)) return s;
    bool erased = true;
    for (std::uint8_t b : h) erased = erased && b == Storage::kErasedByte;
    if (erased) return Status::kEmpty;
    const std::uint32_t length = get_le32(h + 12);
    if (get_le32(h) != kImageMagic || get_le16(h + 4) != kImageVersion ||
        get_le32(h + kCommitOffset) != kCommitMark || length > max_payload()) {
      return Status::kCorrupt;
    }
    std::uint32_t crc = 0xFFFFFFFFu;
    s = crc_of(base(slot), length, crc);
    if (!ok(s)) return s;
    crc = crc32_update(crc, h, 16) ^ 0xFFFFFFFFu;
    if (crc != get_le32(h + 16)) return Status::kCorrupt;
    info.slot = slot;
    info.layout = get_le16(h + 6);
    info.sequence = get_le32(h + 8);
    info.length = length;
    info.crc = crc;
    return Status::kOk;
  }

  // Running CRC-32 (not finalised) of a slot's payload.
  Status crc_of(std::size_t slot_base, std::size_t length, std::uint32_t& crc) const {
    std::uint8_t chunk[64];
    for (std::size_t done = 0; done < length;) {
      const std::size_t n = length - done < sizeof chunk ? length - done : sizeof chunk;
      const Status s = storage_.read(slot_base + kHeaderSize + done, chunk, n);
      if (!ok(s)) return s;
      crc = crc32_update(crc, chunk, n);
      done += n;
    }
    return Status::kOk;
  }

  template <typename Serialise>
  Status save_impl(std::uint16_t layout, Serialise& serialise) {
    if (!mounted_) return Status::kRefused;
    Status s = check_geometry();
    if (!ok(s)) return s;
    const std::uint8_t target = current_.slot == 0 ? 1 : 0;
    const std::size_t blocks_per_slot = slot_size() / storage_.block_size();
    for (std::size_t b = 0; b < blocks_per_slot; ++b) {
      s = storage_.erase(target * blocks_per_slot + b);
      if (!ok(s)) return s;
    }
    ImageWriter writer(storage_, base(target), max_payload());
    s = serialise(writer);
    const Status w = writer.finish();
    if (!ok(s)) return s;
    if (!ok(w)) return w;
    const std::uint32_t sequence = current_.slot == kNoSlot ? 1u : current_.sequence + 1u;
    std::uint8_t h[kHeaderSize];
    for (std::uint8_t& b : h) b = Storage::kErasedByte;
    put_le32(h, kImageMagic);
    put_le16(h + 4, kImageVersion);
    put_le16(h + 6, layout);
    put_le32(h + 8, sequence);
    put_le32(h + 12, static_cast<std::uint32_t>(writer.length()));
    const std::uint32_t crc = crc32_update(writer.crc_, h, 16) ^ 0xFFFFFFFFu;
    put_le32(h + 16, crc);
    s = storage_.program(base(target), h, kCommitOffset);
    if (!ok(s)) return s;
    // Verify everything but the commit mark before the image can become current.
    std::uint8_t back[kHeaderSize];
    s = storage_.read(base(target), back, sizeof back);
    if (!ok(s)) return s;
    std::uint32_t again = 0xFFFFFFFFu;
    s = crc_of(base(target), writer.length(), again);
    if (!ok(s)) return s;
    again = crc32_update(again, back, 16) ^ 0xFFFFFFFFu;
    bool same = again == crc;
    for (std::size_t i = 0; i < kCommitOffset; ++i) same = same && back[i] == h[i];
    if (!same) {
      ++counters_.verify_failures;
      return Status::kCorrupt;
    }
    std::uint8_t mark[4];
    put_le32(mark, kCommitMark);
    s = storage_.program(base(target) + kCommitOffset, mark, sizeof mark);
    if (!ok(s)) return s;
    s = storage_.read(base(target) + kCommitOffset, back, 4);
    if (!ok(s)) return s;
    if (get_le32(back) != kCommitMark) {
      ++counters_.verify_failures;
      return Status::kCorrupt;
    }
    current_.slot = target;
    current_.layout = layout;
    current_.sequence = sequence;
    current_.length = static_cast<std::uint32_t>(writer.length());
    current_.crc = crc;
    return Status::kOk;
  }

  Storage& storage_;
  ImageInfo current_{};
  StoreCounters counters_{};
  bool mounted_ = false;
};

}  // namespace ftskill::persist
