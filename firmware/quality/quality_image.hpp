// firmware/quality/quality_image.hpp — the quality rules image: the evaluator's whole RuleTable as
// one self-contained, versioned, CRC-32-checked byte layout. The host writes it
// (`ftskill quality --rules FILE --write-image IMAGE`); the board takes it through
// QualityEvaluator::load(), which keeps the table it had when the image is refused.
//
// LAYOUT (version 1, little-endian, no padding; docs/compliance.md, "The rules image")
//   offset size  field
//   0      4     magic "QRUL" (0x51 0x52 0x55 0x4C)
//   4      2     layout version (kImageVersion)
//   6      2     header size in bytes (kImageHeaderBytes, 16)
//   8      4     total image size in bytes, the CRC included (kImageBytes, 536)
//   12     4     the table's revision (RuleTable::revision)
//   16     172 x 3  the systems FLS_A (forces), FLS_B (progress), FLS_C (score), each:
//          +0    120  two inputs x five terms (VG ... VB) x (a, b, c), float32 (IEEE-754 bits)
//          +120  20   the five output singletons (VG ... VB), float32
//          +140  4    the no-rule output, float32
//          +144  25   the consequents of R1 ... R25 (Table 1's numbering), 0 (VG) ... 4 (VB)
//          +169  3    reserved, 0
//   532    4     CRC-32 (core/crc.hpp, ISO-HDLC) of every byte before it
//
// GUARANTEES
//   decode_image() checks everything before it writes `out`; on any refusal `out` is untouched.
//   The checks, in order, each with its own TableRefusal: too short for a header, magic, layout
//   version and header size, declared size against the bytes given and the layout's, CRC, then
//   check_table() (not finite, breakpoint order, a consequent beyond VB) and reserved bytes.
//   encode_image() writes exactly kImageBytes or refuses (buffer too small: kFull; a table
//   check_table() refuses: kInvalidArgument) without writing.
// COST: O(536): one CRC pass (table-driven) and one decode pass; a few thousand instructions,
// meant for an image transfer, not for a control period. Stack: one system's copy (about 200
// bytes), not the table's. No heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/status.hpp"
#include "quality/quality.hpp"

namespace ftskill::quality {

constexpr std::uint32_t kImageMagic = 0x4C555251u;  // "QRUL" little-endian
constexpr std::uint16_t kImageVersion = 1;
constexpr std::size_t kImageHeaderBytes = 16;
constexpr std::size_t kSystemBytes = 172;
constexpr std::size_t kImageBytes = kImageHeaderBytes + kSystemCount * kSystemBytes + 4;

TableRefusal decode_image(const std::uint8_t* data, std::size_t len, RuleTable& out);
Status encode_image(const RuleTable& t, std::uint8_t* out, std::size_t capacity, std::size_t& written);

}  // namespace ftskill::quality
