#include "core/text_writer.hpp"

#include "core/hex.hpp"

namespace ftskill {

TextWriter::TextWriter(char* buffer, std::size_t capacity) : buffer_(buffer), capacity_(capacity) {
  buffer_[0] = '\0';
}

void TextWriter::clear() {
  length_ = 0;
  overflowed_ = false;
  buffer_[0] = '\0';
}

TextWriter& TextWriter::ch(char c) {
  if (length_ + 1 < capacity_) {
    buffer_[length_++] = c;
    buffer_[length_] = '\0';
  } else {
    overflowed_ = true;
  }
  return *this;
}

TextWriter& TextWriter::str(const char* s) {
  while (*s != '\0') ch(*s++);
  return *this;
}

TextWriter& TextWriter::token(const char* name) {
  for (; *name != '\0'; ++name) ch(*name == ' ' ? '-' : *name);
  return *this;
}

TextWriter& TextWriter::u64(std::uint64_t v) {
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) ch(digits[--n]);
  return *this;
}

TextWriter& TextWriter::i64(std::int64_t v) {
  if (v < 0) {
    ch('-');
    // Negate in unsigned arithmetic so INT64_MIN is printed correctly.
    return u64(~static_cast<std::uint64_t>(v) + 1u);
  }
  return u64(static_cast<std::uint64_t>(v));
}

TextWriter& TextWriter::hex32(std::uint32_t v) {
  for (int shift = 28; shift >= 0; shift -= 4) ch(hex_digit(v >> shift, true));
  return *this;
}

TextWriter& TextWriter::fixed(std::int64_t scaled, unsigned decimals) {
  std::uint64_t scale = 1;
  for (unsigned i = 0; i < decimals; ++i) scale *= 10;
  std::uint64_t magnitude = scaled < 0 ? ~static_cast<std::uint64_t>(scaled) + 1u : static_cast<std::uint64_t>(scaled);
  if (scaled < 0) ch('-');
  u64(magnitude / scale);
  if (decimals == 0) return *this;
  ch('.');
  std::uint64_t frac = magnitude % scale;
  for (std::uint64_t div = scale / 10; div > 0; div /= 10) {
    ch(static_cast<char>('0' + (frac / div) % 10));
  }
  return *this;
}

}  // namespace ftskill
