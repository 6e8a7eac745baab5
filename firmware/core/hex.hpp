// firmware/core/hex.hpp — hexadecimal digits, the one table of them: SLCAN lines, the lockstep
// link's records, the cell-configuration text, the console and candump lines all spell numbers
// with these.
//
// hex_digit() returns a nibble's digit (0..15; higher bits are ignored), upper case unless
// `lower`; hex_value() returns a character's value 0..15, or -1 for a character that is no hex
// digit (either case accepted).
// write_hex() spells the low `digits` nibbles of `v`, most significant first, upper case, into
// out[0..digits) (no terminator); digits beyond the integer's width are leading zeros.
// read_hex() reads exactly `digits` characters of either case into `out` and returns false,
// leaving `out` untouched, at the first one that is no hex digit; digits beyond the integer's
// width push the first ones out (the value keeps the low nibbles).
// Cost: O(digits), a table look-up a digit; no division, no allocation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill {

constexpr char kHexDigits[] = "0123456789ABCDEF";
constexpr char kHexDigitsLower[] = "0123456789abcdef";

constexpr char hex_digit(std::uint32_t nibble, bool lower = false) {
  return lower ? kHexDigitsLower[nibble & 0xFu] : kHexDigits[nibble & 0xFu];
}

constexpr int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

inline void write_hex(std::uint32_t v, std::size_t digits, char* out) {
  for (std::size_t i = digits; i-- > 0;) {
    out[i] = kHexDigits[v & 0xFu];
    v >>= 4;
  }
}

inline void write_hex(std::uint64_t v, std::size_t digits, char* out) {
  for (std::size_t i = digits; i-- > 0;) {
    out[i] = kHexDigits[v & 0xFu];
    v >>= 4;
  }
}

template <typename U>
[[nodiscard]] bool read_hex(const char* s, std::size_t digits, U& out) {
  static_assert(static_cast<U>(-1) > 0, "read_hex reads into an unsigned integer");
  U v = 0;
  for (std::size_t i = 0; i < digits; ++i) {
    const int d = hex_value(s[i]);
    if (d < 0) return false;
    v = static_cast<U>((v << 4) | static_cast<U>(d));
  }
  out = v;
  return true;
}

}  // namespace ftskill
