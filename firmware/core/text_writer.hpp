// firmware/core/text_writer.hpp — formats text into a caller-owned fixed buffer.
//
// The board has no printf (newlib's pulls in malloc); this writer covers what consoles and logs
// need: strings, signed and unsigned integers, fixed-point decimals. Output that does not fit is
// cut and overflowed() turns true; the buffer always stays NUL-terminated.
// Cost: O(characters written), no allocation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill {

class TextWriter {
 public:
  // buffer must hold capacity bytes, capacity >= 1.
  TextWriter(char* buffer, std::size_t capacity);

  TextWriter& str(const char* s);
  // A name as one console token: each space written as '-' ("error recovery" -> "error-recovery"),
  // so that `key=value` lines split on spaces.
  TextWriter& token(const char* name);
  TextWriter& ch(char c);
  TextWriter& u64(std::uint64_t v);
  TextWriter& i64(std::int64_t v);
  TextWriter& hex32(std::uint32_t v);  // eight lower-case hex digits, no prefix
  // A decimal with `decimals` digits after the point, from a value scaled by 10^decimals.
  TextWriter& fixed(std::int64_t scaled, unsigned decimals);

  const char* c_str() const { return buffer_; }
  std::size_t length() const { return length_; }
  bool overflowed() const { return overflowed_; }
  void clear();

 private:
  char* buffer_;
  std::size_t capacity_;
  std::size_t length_ = 0;
  bool overflowed_ = false;
};

}  // namespace ftskill
