#include "app/board_images.hpp"

namespace ftskill {

using transfer::accept;
using transfer::refuse;
using transfer::TransferRefusal;
using transfer::Verdict;

const ImageRule* BoardImages::rule(std::uint8_t kind) const {
  for (std::size_t i = 0; i < rule_count_; ++i) {
    if (rules_[i].kind == kind) return &rules_[i];
  }
  return nullptr;
}

std::uint32_t BoardImages::kinds_read() const {
  std::uint32_t mask = 0;
  for (std::size_t i = 0; i < rule_count_; ++i) {
    if (rules_[i].read && rules_[i].kind < 32) mask |= 1u << rules_[i].kind;
  }
  return mask;
}

// ---- writing ------------------------------------------------------------------------------------

std::uint32_t BoardImages::image_capacity(std::uint8_t kind) const {
  const ImageRule* r = rule(kind);
  if (r == nullptr || !r->write) return 0;
  const std::size_t store = store_.max_payload();
  return static_cast<std::uint32_t>(store < kStagingCapacity ? store : kStagingCapacity);
}

Verdict BoardImages::begin_image(std::uint8_t kind, std::uint16_t layout, std::uint32_t length) {
  const ImageRule* r = rule(kind);
  if (r == nullptr || !r->write) return refuse(TransferRefusal::kUnknownKind, 0);  // capacity() said 0
  if (r->layout != layout) return refuse(TransferRefusal::kLayoutVersion, r->layout);
  const std::size_t room = store_.capacity_for(kind);
  if (length > room) return refuse(TransferRefusal::kStoreFull, static_cast<std::uint32_t>(room));
  writing_ = true;
  kind_ = kind;
  layout_ = layout;
  length_ = length;
  return accept();
}

Verdict BoardImages::write_image(std::uint32_t offset, const std::uint8_t* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) staging_[offset + i] = bytes[i];
  return accept();
}

Verdict BoardImages::commit_image(std::uint32_t) {
  writing_ = false;
  const Verdict check = owner_.check_image(kind_, layout_, staging_, length_);
  if (!check.accepted) {
    ++refused_;
    last_refused_ = true;
    return check;
  }
  const Status s = store_.save(kind_, layout_, [&](persist::RecordWriter& w) { return w.write(staging_, length_); });
  if (!ok(s)) {
    ++refused_;
    last_refused_ = true;
    return refuse(TransferRefusal::kStoreFull,
                  s == Status::kFull ? static_cast<std::uint32_t>(store_.capacity_for(kind_)) : kFlashFailed);
  }
  ++stored_;
  last_refused_ = false;
  owner_.image_stored(kind_);
  return accept();
}

// ---- reading ------------------------------------------------------------------------------------

const std::uint8_t* BoardImages::stage_record(std::uint8_t kind, std::uint32_t& length) {
  const Result<persist::RecordInfo> info = store_.info(kind);
  if (!info.ok() || info.value().length > kStagingCapacity) return nullptr;
  const Status s = store_.load(kind, [&](persist::RecordReader& reader, const persist::RecordInfo& i) {
    return reader.read(staging_, i.length);
  });
  if (!ok(s)) return nullptr;
  length = length_ = info.value().length;
  return staging_;
}

Verdict BoardImages::open_image(std::uint8_t kind, transfer::ImageEntry& entry) {
  const ImageRule* r = rule(kind);
  if (r == nullptr || !r->read) return refuse(TransferRefusal::kUnknownKind, kinds_read());
  std::uint32_t length = 0;
  // None, too large, or no longer checking: as if there were none.
  if (stage_record(kind, length) == nullptr) return refuse(TransferRefusal::kSize, 0);
  const persist::RecordInfo info = store_.info(kind).value();
  entry = transfer::ImageEntry{kind, info.layout, info.length, info.crc};
  return accept();
}

Verdict BoardImages::read_image(std::uint32_t offset, std::uint8_t* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = staging_[offset + i];
  return accept();
}

bool BoardImages::list_image(std::size_t index, transfer::ImageEntry& out) const {
  std::size_t seen = 0;
  for (std::uint8_t kind = 0; kind < persist::RecordStore::kMaxKinds; ++kind) {
    if (rule(kind) == nullptr || !store_.has(kind)) continue;
    if (seen++ != index) continue;
    const persist::RecordInfo info = store_.info(kind).value();
    out = transfer::ImageEntry{kind, info.layout, info.length, info.crc};
    return true;
  }
  return false;
}

}  // namespace ftskill
