// firmware/kb/kb.cpp — see kb.hpp (the manual, with the image layout).
#include "kb/kb.hpp"

#include <initializer_list>

#include "core/bytes.hpp"
#include "core/contract.hpp"
#include "core/crc.hpp"

namespace ftskill::kb {

namespace {

constexpr std::size_t kCrcOffset = 16;

bool same(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

bool valid_entry(const NormalisedWrench& p, MotionPrimitive m) {
  if (!is_valid_primitive(static_cast<std::uint8_t>(m))) return false;
  for (Unorm v : p) {
    if (v > kUnormOne) return false;
  }
  return true;
}

bool valid_kind(std::uint8_t k) { return k <= static_cast<std::uint8_t>(Kind::kEnhanced); }
bool valid_source(std::uint8_t s) { return s == 0 || s == 1 || s == 0xFF; }

Entry read_entry(const std::uint8_t* p) {
  Entry e{};
  for (std::size_t i = 0; i < e.pattern.size(); ++i) e.pattern[i] = get_le16(p + 2 * i);
  e.motion = static_cast<MotionPrimitive>(p[12]);
  return e;
}

// CRC-32 over the header bytes before the CRC field, then the entries.
std::uint32_t image_crc(const std::uint8_t* image, std::size_t size) {
  std::uint32_t crc = crc32_update(0xFFFFFFFFu, image, kCrcOffset);
  crc = crc32_update(crc, image + kHeaderSize, size - kHeaderSize);
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace

bool parse_kind(const char* s, Kind& out) {
  for (Kind k : {Kind::kGiven, Kind::kAcquired, Kind::kEnhanced}) {
    if (same(s, to_string(k))) {
      out = k;
      return true;
    }
  }
  return false;
}

bool parse_source(const char* s, Source& out) {
  for (Source k : {Source::kChamferedRules, Source::kChamferlessRules, Source::kByHand}) {
    if (same(s, to_string(k))) {
      out = k;
      return true;
    }
  }
  return false;
}

Status KnowledgeBase::add(const NormalisedWrench& pattern, MotionPrimitive motion) {
  if (!valid_entry(pattern, motion)) {
    ++refused_adds_;
    return Status::kInvalidArgument;
  }
  if (size_ == kCapacity) {
    ++refused_adds_;
    return Status::kFull;
  }
  entries_[size_++] = Entry{pattern, motion};
  return Status::kOk;
}

Status KnowledgeBase::assign(const Entry* entries, std::size_t n, Kind kind, Source source) {
  if (n > kCapacity) return Status::kFull;
  FTSKILL_EXPECT(entries != nullptr || n == 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid_entry(entries[i].pattern, entries[i].motion)) return Status::kInvalidArgument;
  }
  for (std::size_t i = 0; i < n; ++i) entries_[i] = entries[i];
  size_ = n;
  kind_ = kind;
  source_ = source;
  return Status::kOk;
}

const Entry& KnowledgeBase::entry(std::size_t i) const {
  FTSKILL_EXPECT(i < size_);
  return entries_[i];
}

std::size_t KnowledgeBase::count(MotionPrimitive m) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < size_; ++i) n += entries_[i].motion == m ? 1u : 0u;
  return n;
}

Result<std::size_t> KnowledgeBase::serialise(std::uint8_t* out, std::size_t out_size) const {
  const std::size_t size = image_size();
  if (out == nullptr || out_size < size) return Status::kOutOfRange;
  for (std::size_t i = 0; i < 4; ++i) out[i] = kImageMagic[i];
  put_le16(out + 4, kImageVersion);
  put_le16(out + 6, static_cast<std::uint16_t>(kHeaderSize));
  out[8] = static_cast<std::uint8_t>(kind_);
  out[9] = static_cast<std::uint8_t>(source_);
  put_le16(out + 10, static_cast<std::uint16_t>(size_));
  put_le16(out + 12, static_cast<std::uint16_t>(kEntrySize));
  put_le16(out + 14, 0);
  for (std::size_t e = 0; e < size_; ++e) {
    std::uint8_t* p = out + kHeaderSize + e * kEntrySize;
    for (std::size_t i = 0; i < entries_[e].pattern.size(); ++i) put_le16(p + 2 * i, entries_[e].pattern[i]);
    p[12] = static_cast<std::uint8_t>(entries_[e].motion);
  }
  put_le32(out + kCrcOffset, image_crc(out, size));
  return size;
}

ImageError KnowledgeBase::check(const std::uint8_t* image, std::size_t size) {
  if (image == nullptr || size < kHeaderSize) return ImageError::kTruncated;
  for (std::size_t i = 0; i < 4; ++i) {
    if (image[i] != kImageMagic[i]) return ImageError::kBadMagic;
  }
  if (get_le16(image + 4) != kImageVersion) return ImageError::kUnsupportedVersion;
  if (get_le16(image + 6) != kHeaderSize || get_le16(image + 12) != kEntrySize) return ImageError::kBadLayout;
  if (!valid_kind(image[8]) || !valid_source(image[9]) || get_le16(image + 14) != 0) return ImageError::kBadMetadata;
  const std::size_t count = get_le16(image + 10);
  if (count > kCapacity) return ImageError::kTooManyEntries;
  if (size != image_size_for(count)) return ImageError::kLengthMismatch;
  if (get_le32(image + kCrcOffset) != image_crc(image, size)) return ImageError::kCrcMismatch;
  for (std::size_t e = 0; e < count; ++e) {
    const Entry entry = read_entry(image + kHeaderSize + e * kEntrySize);
    if (!valid_entry(entry.pattern, entry.motion)) return ImageError::kBadEntry;
  }
  return ImageError::kOk;
}

ImageError KnowledgeBase::parse(const std::uint8_t* image, std::size_t size) {
  const ImageError e = check(image, size);
  if (e != ImageError::kOk) return e;
  // Everything checked: only now replace the content.
  const std::size_t count = get_le16(image + 10);
  for (std::size_t i = 0; i < count; ++i) entries_[i] = read_entry(image + kHeaderSize + i * kEntrySize);
  size_ = count;
  kind_ = static_cast<Kind>(image[8]);
  source_ = static_cast<Source>(image[9]);
  return ImageError::kOk;
}

}  // namespace ftskill::kb
