// firmware/core/hex.hpp — hexadecimal digits, the one table of them: SLCAN lines, the lockstep
// link's records, the cell-configuration text and the console's counters all spell numbers with
// these.
//
// Contract: hex_digit() takes a nibble (0..15; higher bits are ignored) and returns its digit,
// upper case ('0'-'9', 'A'-'F') unless `lower`; hex_value() takes any character and returns its
// value 0..15, or -1 for a character that is no hex digit (either case accepted).
// write_hex() spells the low `digits` nibbles of `v`, most significant first, upper case, into
// out[0..digits) (no terminator); read_hex() reads exactly `digits` characters of either case into
// `out` and returns false, leaving `out` untouched, at the first one that is no hex digit. `digits`
// larger than the integer holds (2 x sizeof) is a contract violation. Cost: O(digits).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/contract.hpp"

namespace ftskill {

constexpr char hex_digit(std::uint32_t nibble, bool lower = false) {
  constexpr char kUpper[] = "0123456789ABCDEF";
  constexpr char kLower[] = "0123456789abcdef";
  return lower ? kLower[nibble & 0xFu] : kUpper[nibble & 0xFu];
}

constexpr int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

template <typename U>
void write_hex(U v, std::size_t digits, char* out) {
  FTSKILL_EXPECT(digits <= 2 * sizeof(U));
  for (std::size_t i = 0; i < digits; ++i) {
    out[digits - 1 - i] = hex_digit(static_cast<std::uint32_t>(v & 0xFu));
    v = static_cast<U>(v >> 4);
  }
}

template <typename U>
[[nodiscard]] bool read_hex(const char* s, std::size_t digits, U& out) {
  FTSKILL_EXPECT(digits <= 2 * sizeof(U));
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
