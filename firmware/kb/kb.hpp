// firmware/kb/kb.hpp — the primitive knowledge bases of seed 000 §4.2: a bounded store of
// (normalised F/T pattern, motion primitive) pairs and its versioned binary image.
//
// The same store holds the Given PKB (GVN-PKB, shipped as data: kb/given_pkb.hpp and
// docs/data/gvn-pkb.csv), the Acquired PKB (ACQ-PKB, filled by the acquisition behaviour in
// firmware/skill with the motions the fuzzy rules named) and, later, the Enhanced KB the NNC grows.
//
// Guarantees.
//   - Capacity kCapacity is a compile-time constant. add() on a full store returns Status::kFull and
//     changes nothing (it never overwrites); every refused add() is counted (refused_adds()).
//   - parse() validates the WHOLE image (layout, counts, CRC-32, every entry) before it touches the
//     store: on any error it returns the reason and the previous content, kind and source stay.
//   - serialise() writes exactly image_size() bytes or nothing.
//
// Binary image, format version 1, all integers little-endian (docs/fuzzy.md "Knowledge-base format"):
//   offset size field
//   0      4    magic "FTKB" (0x46 0x54 0x4B 0x42)
//   4      2    format version (1)
//   6      2    header size in bytes (20)
//   8      1    kind: 0 given, 1 acquired, 2 enhanced
//   9      1    source of the motions: 0 chamfered rules, 1 chamferless rules, 0xFF given by hand
//   10     2    entry count (<= kCapacity)
//   12     2    entry size in bytes (13)
//   14     2    reserved, 0
//   16     4    CRC-32 (firmware/core/crc.hpp, ISO-HDLC) over bytes [0,16) then every entry byte
//   20     13*n entries: fx, fy, fz, mx, my, mz as u16 Unorm (1.0 = 32768), then the motion (u8,
//               MotionPrimitive's code 0..11)
//
// Cost: add O(1); count(m) O(n); serialise/parse O(n) with one CRC pass; no allocation.
// Memory: kCapacity x 14 B (+ a few bytes) per store. Not thread-safe: one owner at a time.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/motion.hpp"
#include "core/normalised_wrench.hpp"
#include "platform/status.hpp"

namespace ftskill::kb {

constexpr std::size_t kCapacity = 128;

struct Entry {
  NormalisedWrench pattern;
  MotionPrimitive motion;
};

enum class Kind : std::uint8_t { kGiven = 0, kAcquired = 1, kEnhanced = 2 };
enum class Source : std::uint8_t { kChamferedRules = 0, kChamferlessRules = 1, kByHand = 0xFF };

constexpr const char* to_string(Kind k) {
  return k == Kind::kGiven ? "given" : (k == Kind::kAcquired ? "acquired" : "enhanced");
}
constexpr const char* to_string(Source s) {
  return s == Source::kChamferedRules ? "chamfered" : (s == Source::kChamferlessRules ? "chamferless" : "hand");
}
// Parse the spellings of to_string(); false (out unchanged) for anything else.
bool parse_kind(const char* s, Kind& out);
bool parse_source(const char* s, Source& out);

// Image layout constants (see the table above).
constexpr std::uint8_t kImageMagic[4] = {'F', 'T', 'K', 'B'};
constexpr std::uint16_t kImageVersion = 1;
constexpr std::size_t kHeaderSize = 20;
constexpr std::size_t kEntrySize = 13;
constexpr std::size_t image_size_for(std::size_t entries) { return kHeaderSize + entries * kEntrySize; }
constexpr std::size_t kMaxImageSize = image_size_for(kCapacity);

// Why an image was refused. kOk means accepted.
enum class [[nodiscard]] ImageError : std::uint8_t {
  kOk = 0,
  kTruncated,           // shorter than the header
  kBadMagic,            // not a knowledge-base image
  kUnsupportedVersion,  // a format version this firmware does not read
  kBadLayout,           // header or entry size not the version's
  kBadMetadata,         // unknown kind or source code, or reserved field not 0
  kTooManyEntries,      // entry count above kCapacity
  kLengthMismatch,      // image length is not header + count x entry size
  kCrcMismatch,         // CRC-32 does not match the content
  kBadEntry,            // a component above 1.0 or a motion code outside 0..11
};
constexpr const char* to_string(ImageError e) {
  switch (e) {
    case ImageError::kOk: return "ok";
    case ImageError::kTruncated: return "truncated: shorter than the 20-byte header";
    case ImageError::kBadMagic: return "bad magic: not an FTKB knowledge-base image";
    case ImageError::kUnsupportedVersion: return "unsupported format version";
    case ImageError::kBadLayout: return "bad layout: header or entry size not 20/13";
    case ImageError::kBadMetadata: return "bad metadata: unknown kind or source, or reserved field set";
    case ImageError::kTooManyEntries: return "too many entries for this firmware's capacity";
    case ImageError::kLengthMismatch: return "length mismatch: size is not header + count x 13";
    case ImageError::kCrcMismatch: return "crc mismatch: image is corrupt";
    case ImageError::kBadEntry: return "bad entry: component above 1.0 or motion code outside 0..11";
  }
  return "unknown";
}

class KnowledgeBase {
 public:
  static constexpr std::size_t kCapacity = kb::kCapacity;

  constexpr explicit KnowledgeBase(Kind kind = Kind::kAcquired, Source source = Source::kChamferedRules)
      : entries_{}, size_(0), kind_(kind), source_(source), refused_adds_(0) {}

  // Appends a pair. kInvalidArgument if motion is not one of the twelve (kNone included) or a
  // component is above kUnormOne; kFull at capacity. Nothing changes unless kOk.
  [[nodiscard]] Status add(const NormalisedWrench& pattern, MotionPrimitive motion);
  [[nodiscard]] Status add(const Entry& e) { return add(e.pattern, e.motion); }

  // Replaces the whole content with entries[0..n) (all or nothing: the same checks as add(), and
  // kFull if n > kCapacity, checked before anything changes). Sets kind and source.
  [[nodiscard]] Status assign(const Entry* entries, std::size_t n, Kind kind, Source source);

  void clear() { size_ = 0; }
  void set_origin(Kind kind, Source source) {
    kind_ = kind;
    source_ = source;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == kCapacity; }
  Kind kind() const { return kind_; }
  Source source() const { return source_; }
  // Contract: i < size().
  const Entry& entry(std::size_t i) const;
  // How many entries name motion m. O(size).
  std::size_t count(MotionPrimitive m) const;
  // add() calls refused since construction (full or invalid).
  std::uint32_t refused_adds() const { return refused_adds_; }

  std::size_t image_size() const { return image_size_for(size_); }
  // Writes the image to out[0..image_size()). kOutOfRange (nothing written) if out_size is too small.
  [[nodiscard]] Result<std::size_t> serialise(std::uint8_t* out, std::size_t out_size) const;
  // Replaces the content with the image's, or returns why not and keeps everything as it was.
  ImageError parse(const std::uint8_t* image, std::size_t size);
  // What parse() would answer, changing nothing (an image transfer checks before it stores). O(n).
  static ImageError check(const std::uint8_t* image, std::size_t size);

 private:
  Entry entries_[kCapacity];
  std::size_t size_;
  Kind kind_;
  Source source_;
  std::uint32_t refused_adds_;
};

}  // namespace ftskill::kb
