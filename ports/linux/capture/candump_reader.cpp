// ports/linux/capture/candump_reader.cpp — can-utils log lines (see candump_reader.hpp).
#include "capture/candump_reader.hpp"

#include <cstring>

#include "core/hex.hpp"

namespace ftskill::capture {
namespace {

// core's hex_value() as a table: one lookup a digit on the reader's hot path.
struct HexTable {
  std::int8_t v[256];
  constexpr HexTable() : v() {
    for (int i = 0; i < 256; ++i) v[i] = static_cast<std::int8_t>(hex_value(static_cast<char>(i)));
  }
};
constexpr HexTable kHex;

inline int hex(char c) { return kHex.v[static_cast<unsigned char>(c)]; }
inline bool is_space(char c) { return c == ' ' || c == '\t'; }

CandumpLineResult fail(CandumpLineError& e, const char* line, const char* at, const char* what) {
  e.column = static_cast<std::size_t>(at - line) + 1;
  e.what = what;
  return CandumpLineResult::kError;
}

}  // namespace

CandumpLineResult parse_candump_line(const char* begin, const char* end, CaptureFrame& out, std::string_view& iface,
                                     CandumpLineError& error) {
  const char* line = begin;
  while (end > begin && (end[-1] == '\r' || is_space(end[-1]))) --end;
  const char* p = begin;
  while (p < end && is_space(*p)) ++p;
  if (p == end) return CandumpLineResult::kBlank;

  // (seconds.fraction)
  if (*p != '(') return fail(error, line, p, "expected '(' starting the timestamp");
  ++p;
  std::int64_t sec = 0;
  int digits = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    // int64 nanoseconds hold 9223372036 s (the year 2262): more is not a capture time.
    if (++digits > 10) return fail(error, line, p, "timestamp seconds out of range");
    sec = sec * 10 + (*p - '0');
    ++p;
  }
  if (digits == 0) return fail(error, line, p, "expected digits in the timestamp");
  if (sec > 9223372035LL) return fail(error, line, begin, "timestamp seconds out of range");
  std::int64_t ns = 0;
  if (p < end && *p == '.') {
    ++p;
    int frac = 0;
    while (p < end && *p >= '0' && *p <= '9') {
      if (frac < 9) ns = ns * 10 + (*p - '0');
      ++frac;
      ++p;
    }
    if (frac == 0) return fail(error, line, p, "expected digits after '.' in the timestamp");
    for (int i = frac; i < 9; ++i) ns *= 10;
  }
  if (p >= end || *p != ')') return fail(error, line, p, "expected ')' closing the timestamp");
  ++p;
  out.time_ns = sec * 1000000000LL + ns;

  // interface
  if (p >= end || !is_space(*p)) return fail(error, line, p, "expected a space before the interface name");
  while (p < end && is_space(*p)) ++p;
  const char* name = p;
  while (p < end && !is_space(*p)) ++p;
  if (p == name) return fail(error, line, p, "expected an interface name");
  iface = std::string_view(name, static_cast<std::size_t>(p - name));
  if (p >= end) return fail(error, line, p, "expected a frame after the interface name");
  while (p < end && is_space(*p)) ++p;

  // identifier
  const char* id_start = p;
  std::uint32_t id = 0;
  while (p < end && hex(*p) >= 0) {
    if (p - id_start >= 8) return fail(error, line, p, "identifier longer than 8 hex digits");
    id = (id << 4) | static_cast<std::uint32_t>(hex(*p));
    ++p;
  }
  if (p >= end || *p != '#') return fail(error, line, p, "expected '#' after the identifier");
  const long id_digits = p - id_start;
  out.kind = FrameKind::kData;
  out.fd = false;
  out.fd_flags = 0;
  if (id_digits == 3) {
    if (id > 0x7FFu) return fail(error, line, id_start, "standard identifier above 7FF");
    out.id = id;
    out.extended = false;
  } else if (id_digits == 8) {
    if (id & 0x20000000u) {
      out.kind = FrameKind::kError;
      out.id = id & 0x1FFFFFFFu;
      out.extended = false;
    } else {
      out.id = id & 0x1FFFFFFFu;
      out.extended = true;
    }
  } else {
    return fail(error, line, id_start, "identifier must have 3 (standard) or 8 (extended) hex digits");
  }
  ++p;  // '#'

  std::size_t max_len = 8;
  if (p < end && *p == '#') {
    if (out.kind == FrameKind::kError) return fail(error, line, p, "an error frame cannot be CAN FD");
    ++p;
    if (p >= end || hex(*p) < 0) return fail(error, line, p, "expected the CAN FD flags digit after '##'");
    out.fd = true;
    out.fd_flags = static_cast<std::uint8_t>(hex(*p));
    ++p;
    max_len = CaptureFrame::kMaxData;
  } else if (p < end && (*p == 'R' || *p == 'r')) {
    if (out.kind == FrameKind::kError) return fail(error, line, p, "an error frame cannot be remote");
    ++p;
    out.kind = FrameKind::kRemote;
    out.len = 0;
    if (p < end && *p >= '0' && *p <= '8') {
      out.len = static_cast<std::uint8_t>(*p - '0');
      ++p;
    }
    goto suffix;
  }
  {
    std::size_t n = 0;
    while (p < end && !is_space(*p)) {
      if (*p == '.') {
        ++p;
        continue;
      }
      if (*p == '_' && !out.fd) break;
      const int hi = hex(*p);
      if (hi < 0) return fail(error, line, p, "expected a hex digit in the data");
      if (p + 1 >= end || hex(p[1]) < 0) return fail(error, line, p, "data byte with an odd number of hex digits");
      if (n >= max_len) return fail(error, line, p, out.fd ? "more than 64 data bytes" : "more than 8 data bytes");
      out.data[n++] = static_cast<std::uint8_t>((hi << 4) | hex(p[1]));
      p += 2;
    }
    out.len = static_cast<std::uint8_t>(n);
    if (p < end && *p == '_') {
      ++p;
      if (n != 8 || p >= end || hex(*p) < 9) return fail(error, line, p, "a raw DLC '_X' needs 8 data bytes and X in 9..F");
      ++p;
    }
  }
suffix:
  out.direction = Direction::kUnknown;
  if (p < end) {
    if (!is_space(*p)) return fail(error, line, p, "unexpected character after the frame");
    while (p < end && is_space(*p)) ++p;
    if (*p == 'R') {
      out.direction = Direction::kReceived;
    } else if (*p == 'T') {
      out.direction = Direction::kTransmitted;
    } else {
      return fail(error, line, p, "expected R or T (direction) after the frame");
    }
    ++p;
    if (p != end) return fail(error, line, p, "unexpected text after the direction");
  }
  return CandumpLineResult::kFrame;
}

}  // namespace ftskill::capture
