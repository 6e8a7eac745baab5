// firmware/core/bytes.hpp — little-endian integers in byte buffers: the one place that knows how
// ftskill lays a 16- or 32-bit value into bytes (CAN payloads, flash images, knowledge-base and
// weight images are all little-endian; only the pcap SocketCAN header is big-endian, and the host
// writer says so where it writes it).
//
// Contract: `p` points at 2 (16-bit) or 4 (32-bit) bytes the caller owns; no alignment is needed.
// Nothing is checked: a short buffer is the caller's contract violation. Cost: a few instructions.
// float_bits / bits_float: a float as its IEEE-754 bits and back, so a record carries it unrounded.
#pragma once

#include <cstdint>
#include <cstring>

namespace ftskill {

constexpr void put_le16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

constexpr void put_le32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
  p[3] = static_cast<std::uint8_t>(v >> 24);
}

constexpr std::uint16_t get_le16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<std::uint16_t>(p[1]) << 8));
}

constexpr std::uint32_t get_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// The IEEE-754 bits of f, and the float of such bits (memcpy: no aliasing, a move on the M4).
inline std::uint32_t float_bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

inline float bits_float(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

}  // namespace ftskill
