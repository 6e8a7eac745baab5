// tests/firmware/persist/record_store_harness.hpp — what the record store's tests share: a Storage
// wrapper that counts erases per block (over the power-cut fake, tests/doubles/flash_storage_fake,
// or over a plain RamFlash for long runs), payload makers, a chunked serialiser and a boot that
// loads every kind.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "persist/record_store.hpp"
#include "platform/storage.hpp"

namespace ftskill::test {

// Forwards every call to the wrapped Storage and counts the erase() calls it passed on, per block
// (also the ones the wrapped Storage failed, e.g. a power cut: the cell was stressed either way).
class EraseCountingStorage final : public Storage {
 public:
  explicit EraseCountingStorage(Storage& inner) : inner_(inner), erases_(inner.size() / inner.block_size(), 0) {}

  std::size_t size() const override { return inner_.size(); }
  std::size_t block_size() const override { return inner_.block_size(); }
  std::size_t program_unit() const override { return inner_.program_unit(); }
  Status read(std::size_t offset, std::uint8_t* out, std::size_t len) const override {
    return inner_.read(offset, out, len);
  }
  Status erase(std::size_t block) override {
    if (block < erases_.size()) ++erases_[block];
    return inner_.erase(block);
  }
  Status program(std::size_t offset, const std::uint8_t* data, std::size_t len) override {
    ++programs_;
    return inner_.program(offset, data, len);
  }

  const std::vector<std::uint32_t>& erases() const { return erases_; }
  std::uint64_t programs() const { return programs_; }

 private:
  Storage& inner_;
  std::vector<std::uint32_t> erases_;
  std::uint64_t programs_ = 0;
};

inline std::vector<std::uint8_t> payload_of(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + 31 * i + (i >> 5));
  return v;
}

// Several writes of odd sizes, as a real serialiser makes them, into any sink with write(p, n)
// (persist::RecordWriter, persist::ImageWriter).
template <typename Sink>
Status write_in_pieces(Sink& w, const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  std::size_t piece = 1;
  while (done < bytes.size()) {
    const std::size_t n = bytes.size() - done < piece ? bytes.size() - done : piece;
    const Status s = w.write(bytes.data() + done, n);
    if (!ok(s)) return s;
    done += n;
    piece = piece * 3 % 97 + 1;
  }
  return Status::kOk;
}

inline Status save_bytes(persist::RecordStore& store, std::uint8_t kind, const std::vector<std::uint8_t>& bytes,
                         std::uint16_t layout = 0x0100) {
  return store.save(kind, layout, [&](persist::RecordWriter& w) { return write_in_pieces(w, bytes); });
}

// The payload of a kind as load() returns it; empty when there is none or it does not load.
inline std::vector<std::uint8_t> load_bytes(const persist::RecordStore& store, std::uint8_t kind,
                                            Status* status = nullptr) {
  std::vector<std::uint8_t> out;
  const Status s = store.load(kind, [&](persist::RecordReader& r, const persist::RecordInfo& info) {
    out.resize(info.length);
    return r.read(out.data(), out.size());
  });
  if (status != nullptr) *status = s;
  if (!ok(s)) out.clear();
  return out;
}

using Contents = std::array<std::vector<std::uint8_t>, persist::RecordStore::kMaxKinds>;

// A boot: mount a new store over the storage and load every kind.
inline Contents boot_and_load_all(Storage& storage) {
  persist::RecordStore store(storage);
  (void)store.mount();
  Contents c;
  for (std::uint8_t k = 0; k < persist::RecordStore::kMaxKinds; ++k) c[k] = load_bytes(store, k);
  return c;
}

}  // namespace ftskill::test
