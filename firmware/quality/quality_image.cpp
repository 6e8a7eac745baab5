// firmware/quality/quality_image.cpp — the rules image's encoding and decoding. The layout and
// the guarantees are in quality_image.hpp.
#include "quality/quality_image.hpp"

#include "core/bytes.hpp"
#include "core/crc.hpp"

namespace ftskill::quality {

namespace {

constexpr std::size_t kTermsBytes = 2 * kGradeCount * 3 * 4;                   // 120
constexpr std::size_t kOutputsOffset = kTermsBytes;                           // 120
constexpr std::size_t kNoRuleOffset = kOutputsOffset + 4 * kGradeCount;       // 140
constexpr std::size_t kConsequentsOffset = kNoRuleOffset + 4;                 // 144
constexpr std::size_t kReservedOffset = kConsequentsOffset + kRulesPerSystem;  // 169
static_assert(kReservedOffset + 3 == kSystemBytes, "one system's layout");
static_assert(kImageBytes == 536, "the layout of version 1");

float get_float(const std::uint8_t* p) { return bits_float(get_le32(p)); }
void put_float(std::uint8_t* p, float v) { put_le32(p, float_bits(v)); }

void read_system(const std::uint8_t* p, FuzzySystem& s) {
  for (int i = 0; i < 2; ++i) {
    for (int g = 0; g < kGradeCount; ++g) {
      const std::uint8_t* t = p + 12 * (kGradeCount * i + g);
      s.input[i].term[g] = Triangle{get_float(t), get_float(t + 4), get_float(t + 8)};
    }
  }
  for (int g = 0; g < kGradeCount; ++g) s.output[g] = get_float(p + kOutputsOffset + 4 * g);
  s.no_rule_output = get_float(p + kNoRuleOffset);
  for (int k = 0; k < kRulesPerSystem; ++k) s.consequent[k] = static_cast<Grade>(p[kConsequentsOffset + k]);
}

void write_system(const FuzzySystem& s, std::uint8_t* p) {
  for (int i = 0; i < 2; ++i) {
    for (int g = 0; g < kGradeCount; ++g) {
      std::uint8_t* t = p + 12 * (kGradeCount * i + g);
      put_float(t, s.input[i].term[g].a);
      put_float(t + 4, s.input[i].term[g].b);
      put_float(t + 8, s.input[i].term[g].c);
    }
  }
  for (int g = 0; g < kGradeCount; ++g) put_float(p + kOutputsOffset + 4 * g, s.output[g]);
  put_float(p + kNoRuleOffset, s.no_rule_output);
  for (int k = 0; k < kRulesPerSystem; ++k) p[kConsequentsOffset + k] = static_cast<std::uint8_t>(s.consequent[k]);
  for (std::size_t r = 0; r < 3; ++r) p[kReservedOffset + r] = 0;
}

}  // namespace

TableRefusal decode_image(const std::uint8_t* data, std::size_t len, RuleTable& out) {
  if (data == nullptr || len < kImageHeaderBytes) return TableRefusal::kTooShort;
  if (get_le32(data) != kImageMagic) return TableRefusal::kBadMagic;
  if (get_le16(data + 4) != kImageVersion || get_le16(data + 6) != kImageHeaderBytes) return TableRefusal::kVersion;
  const std::uint32_t size = get_le32(data + 8);
  if (size != len || size != kImageBytes) return TableRefusal::kSize;
  if (get_le32(data + size - 4) != crc32(data, size - 4)) return TableRefusal::kCrc;
  // Every system checked from a copy of one system (not of the table: the stack stays small),
  // then decoded into `out` only when all three pass.
  for (int k = 0; k < kSystemCount; ++k) {
    FuzzySystem s{};
    read_system(data + kImageHeaderBytes + kSystemBytes * k, s);
    const TableRefusal r = check_system(s);
    if (r != TableRefusal::kNone) return r;
  }
  for (int k = 0; k < kSystemCount; ++k) {
    const std::uint8_t* reserved = data + kImageHeaderBytes + kSystemBytes * k + kReservedOffset;
    if (reserved[0] != 0 || reserved[1] != 0 || reserved[2] != 0) return TableRefusal::kInvalidField;
  }
  out.revision = get_le32(data + 12);
  for (int k = 0; k < kSystemCount; ++k) read_system(data + kImageHeaderBytes + kSystemBytes * k, out.system[k]);
  return TableRefusal::kNone;
}

Status encode_image(const RuleTable& t, std::uint8_t* out, std::size_t capacity, std::size_t& written) {
  if (check_table(t) != TableRefusal::kNone) return Status::kInvalidArgument;
  if (out == nullptr || capacity < kImageBytes) return Status::kFull;
  put_le32(out, kImageMagic);
  put_le16(out + 4, kImageVersion);
  put_le16(out + 6, static_cast<std::uint16_t>(kImageHeaderBytes));
  put_le32(out + 8, static_cast<std::uint32_t>(kImageBytes));
  put_le32(out + 12, t.revision);
  for (int k = 0; k < kSystemCount; ++k) write_system(t.system[k], out + kImageHeaderBytes + kSystemBytes * k);
  put_le32(out + kImageBytes - 4, crc32(out, kImageBytes - 4));
  written = kImageBytes;
  return Status::kOk;
}

}  // namespace ftskill::quality
