// ports/linux/capture/candump_reader.cpp — candump's log and screen lines (see candump_reader.hpp).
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

// The screen format from the identifier on (see the header): `p` is just past the id's digits.
CandumpLineResult parse_screen_frame(const char* line, const char* p, const char* end, const char* id_start,
                                     std::uint32_t id, long id_digits, CaptureFrame& out, CandumpLineError& error) {
  if (p >= end || !is_space(*p)) return fail(error, line, p, "expected '#' or a space after the identifier");
  out.kind = FrameKind::kData;
  if (id_digits >= 1 && id_digits <= 3) {
    if (id > 0x7FFu) return fail(error, line, id_start, "standard identifier above 7FF");
    out.id = id;
    out.extended = false;
  } else if (id_digits == 8) {
    out.kind = (id & 0x20000000u) ? FrameKind::kError : FrameKind::kData;
    out.id = id & 0x1FFFFFFFu;
    out.extended = out.kind != FrameKind::kError;
  } else {
    return fail(error, line, id_start, "identifier must have 3 (standard) or 8 (extended) hex digits");
  }
  while (p < end && is_space(*p)) ++p;
  // [len] classic, [NN] CAN FD, {X} classic with a raw DLC
  std::size_t len = 0;
  if (p < end && *p == '[') {
    ++p;
    const char* d = p;
    while (p < end && *p >= '0' && *p <= '9') len = len * 10 + static_cast<std::size_t>(*p++ - '0');
    if (p - d < 1 || p - d > 2 || p >= end || *p != ']') return fail(error, line, d, "expected the length as [N] or [NN]");
    if (p - d == 2) {
      if (out.kind == FrameKind::kError) return fail(error, line, d, "an error frame cannot be CAN FD");
      out.fd = true;
    }
    if (len > (out.fd ? CaptureFrame::kMaxData : 8u)) return fail(error, line, d, out.fd ? "CAN FD length above 64" : "classic length above 8");
    ++p;
  } else if (p < end && *p == '{') {
    if (p + 2 >= end || hex(p[1]) < 0 || p[2] != '}') return fail(error, line, p, "expected a raw DLC as {X}");
    len = hex(p[1]) > 8 ? 8u : static_cast<std::size_t>(hex(p[1]));
    p += 3;
  } else {
    return fail(error, line, p, "expected '[' with the length after the identifier");
  }
  while (p < end && is_space(*p)) ++p;
  static constexpr char kRemote[] = "remote request";
  if (p < end && *p == 'r' && static_cast<std::size_t>(end - p) >= sizeof kRemote - 1 &&
      std::memcmp(p, kRemote, sizeof kRemote - 1) == 0) {
    if (out.fd || out.kind == FrameKind::kError) return fail(error, line, p, "only a classic data frame can be a remote request");
    out.kind = FrameKind::kRemote;
    out.len = static_cast<std::uint8_t>(len);
    p += sizeof kRemote - 1;
    if (p != end) return fail(error, line, p, "unexpected text after 'remote request'");
    return CandumpLineResult::kFrame;
  }
  std::size_t n = 0;
  while (n < len) {
    if (p >= end) return fail(error, line, p, "fewer data bytes than the length says");
    // The common case first: two hex digits and a space (or the line's end).
    if (end - p >= 2 && hex(p[0]) >= 0 && hex(p[1]) >= 0 && (end - p == 2 || p[2] == ' ')) {
      out.data[n++] = static_cast<std::uint8_t>((hex(p[0]) << 4) | hex(p[1]));
      p += end - p == 2 ? 2 : 3;
      while (p < end && is_space(*p)) ++p;
      continue;
    }
    const char* t = p;
    while (p < end && !is_space(*p)) ++p;
    if (p - t == 2 && hex(t[0]) >= 0 && hex(t[1]) >= 0) {
      out.data[n++] = static_cast<std::uint8_t>((hex(t[0]) << 4) | hex(t[1]));
    } else if (p - t == 8 && std::strspn(t, "01") >= 8) {  // -B: binary
      std::uint8_t b = 0;
      for (int i = 0; i < 8; ++i) b = static_cast<std::uint8_t>((b << 1) | (t[i] - '0'));
      out.data[n++] = b;
    } else {
      return fail(error, line, t, "expected a data byte (two hex digits)");
    }
    while (p < end && is_space(*p)) ++p;
  }
  out.len = static_cast<std::uint8_t>(n);
  if (p == end) return CandumpLineResult::kFrame;
  static constexpr char kError[] = "ERRORFRAME";
  if (out.kind == FrameKind::kError && static_cast<std::size_t>(end - p) == sizeof kError - 1 &&
      std::memcmp(p, kError, sizeof kError - 1) == 0) {
    return CandumpLineResult::kFrame;
  }
  if (*p == '\'' && end - p >= 2 && end[-1] == '\'') return CandumpLineResult::kFrame;  // -a: the ASCII column
  return fail(error, line, p, "unexpected text after the data bytes");
}

}  // namespace

CandumpLineResult parse_candump_line(const char* begin, const char* end, CaptureFrame& out, std::string_view& iface,
                                     CandumpLineError& error) {
  CandumpLineForm form;
  return parse_candump_line(begin, end, out, iface, error, form);
}

CandumpLineResult parse_candump_line(const char* begin, const char* end, CaptureFrame& out, std::string_view& iface,
                                     CandumpLineError& error, CandumpLineForm& form) {
  const char* line = begin;
  while (end > begin && (end[-1] == '\r' || is_space(end[-1]))) --end;
  const char* p = begin;
  while (p < end && is_space(*p)) ++p;
  if (p == end) return CandumpLineResult::kBlank;
  form = CandumpLineForm{};
  int digits = 0;

  // (seconds.fraction) or (YYYY-MM-DD HH:MM:SS.fraction); the screen format may have none
  if (*p == '(') {
    ++p;
    std::int64_t sec = 0;
    {
      // int64 nanoseconds hold 9223372036 s (the year 2262): more is not a capture time.
      const char* const limit = end - p > 10 ? p + 10 : end;
      const char* const first = p;
      while (p < limit && static_cast<unsigned char>(*p - '0') <= 9) sec = sec * 10 + (*p++ - '0');
      digits = static_cast<int>(p - first);
      if (p < end && static_cast<unsigned char>(*p - '0') <= 9) return fail(error, line, p, "timestamp seconds out of range");
    }
    if (digits == 4 && p < end && *p == '-') {  // -tA: a local date and time
      static constexpr char kShape[] = "dddd-dd-dd dd:dd:dd";
      const char* d = p - 4;
      for (int i = 0; i < 19; ++i) {
        const bool want_digit = kShape[i] == 'd';
        if (d + i >= end || (want_digit ? (d[i] < '0' || d[i] > '9') : d[i] != kShape[i])) {
          return fail(error, line, d + i, "expected a date and time YYYY-MM-DD HH:MM:SS");
        }
      }
      form.time = CandumpLineForm::Time::kLocalDate;
      form.date = d;
      p = d + 19;
      sec = 0;
      digits = 10;
    }
    if (digits == 0) return fail(error, line, p, "expected digits in the timestamp");
    if (sec > 9223372035LL) return fail(error, line, begin, "timestamp seconds out of range");
    std::int64_t ns = 0;
    if (p < end && *p == '.') {
      ++p;
      int frac = 0;  // digits kept, at most 9
      const char* const limit = end - p > 9 ? p + 9 : end;
      const char* const first = p;
      while (p < limit && static_cast<unsigned char>(*p - '0') <= 9) ns = ns * 10 + (*p++ - '0');
      frac = static_cast<int>(p - first);
      while (p < end && static_cast<unsigned char>(*p - '0') <= 9) ++p;  // beyond nanoseconds: dropped
      if (frac == 0) return fail(error, line, p, "expected digits after '.' in the timestamp");
      static constexpr std::int64_t kScale[10] = {1000000000, 100000000, 10000000, 1000000, 100000, 10000, 1000, 100, 10, 1};
      ns *= kScale[frac];
    }
    if (p >= end || *p != ')') return fail(error, line, p, "expected ')' closing the timestamp");
    ++p;
    out.time_ns = sec * 1000000000LL + ns;
    if (p >= end || !is_space(*p)) return fail(error, line, p, "expected a space before the interface name");
    while (p < end && is_space(*p)) ++p;
  } else {
    form.time = CandumpLineForm::Time::kNone;
    out.time_ns = 0;
  }

  // interface
  const char* name = p;
  while (p < end && !is_space(*p)) ++p;
  if (p == name) return fail(error, line, p, "expected an interface name");
  iface = std::string_view(name, static_cast<std::size_t>(p - name));
  if (p >= end) return fail(error, line, p, "expected a frame after the interface name");
  while (p < end && is_space(*p)) ++p;

  out.fd = false;
  out.fd_flags = 0;
  out.direction = Direction::kUnknown;
  // -x: RX/TX and the CAN FD flags "B -" / "- E" (screen format only)
  bool extra = false;
  if (end - p >= 3 && (p[0] == 'R' || p[0] == 'T') && p[1] == 'X' && is_space(p[2])) {
    out.direction = p[0] == 'R' ? Direction::kReceived : Direction::kTransmitted;
    p += 2;
    for (int k = 0; k < 2; ++k) {
      while (p < end && is_space(*p)) ++p;
      const char want = k == 0 ? 'B' : 'E';
      if (p >= end || (*p != want && *p != '-')) return fail(error, line, p, k == 0 ? "expected B or - (bit rate switch) after RX/TX" : "expected E or - (error state) after the bit rate switch");
      if (*p == want) out.fd_flags |= k == 0 ? 0x01u : 0x02u;
      ++p;
    }
    while (p < end && is_space(*p)) ++p;
    extra = true;
  }

  // identifier
  const char* id_start = p;
  std::uint32_t id = 0;
  while (p < end && hex(*p) >= 0) {
    if (p - id_start >= 8) return fail(error, line, p, "identifier longer than 8 hex digits");
    id = (id << 4) | static_cast<std::uint32_t>(hex(*p));
    ++p;
  }
  const long id_digits = p - id_start;
  if (extra || form.time == CandumpLineForm::Time::kNone || form.time == CandumpLineForm::Time::kLocalDate ||
      (p < end && is_space(*p))) {
    form.screen = true;
    if (form.time == CandumpLineForm::Time::kGiven && digits < 10) form.time = CandumpLineForm::Time::kRelative;
    const std::uint8_t flags = out.fd_flags;
    const CandumpLineResult r = parse_screen_frame(line, p, end, id_start, id, id_digits, out, error);
    if (!out.fd) out.fd_flags = 0;
    else out.fd_flags = flags;
    return r;
  }
  if (p >= end || *p != '#') return fail(error, line, p, "expected '#' after the identifier");
  out.kind = FrameKind::kData;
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
