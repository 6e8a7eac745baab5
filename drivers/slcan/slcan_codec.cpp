#include "slcan/slcan_codec.hpp"

#include "core/hex.hpp"

namespace ftskill::slcan {

int bitrate_code(std::uint32_t bitrate) {
  for (int i = 0; i < 9; ++i) {
    if (kBitrates[i] == bitrate) return i;
  }
  return -1;
}

std::size_t format_frame(const CanFrame& frame, char* out, std::size_t cap, std::int32_t timestamp_ms) {
  if (!frame.valid()) return 0;
  const std::size_t id_digits = frame.extended ? 8 : 3;
  const std::size_t data_digits = frame.remote ? 0 : 2u * frame.dlc;
  const std::size_t len = 1 + id_digits + 1 + data_digits + (timestamp_ms >= 0 ? 4 : 0) + 1;
  if (cap < len) return 0;
  std::size_t n = 0;
  out[n++] = frame.remote ? (frame.extended ? 'R' : 'r') : (frame.extended ? 'T' : 't');
  write_hex(frame.id, id_digits, out + n);
  n += id_digits;
  out[n++] = static_cast<char>('0' + frame.dlc);
  for (std::size_t i = 0; i < data_digits / 2; ++i) {
    write_hex(std::uint32_t{frame.data[i]}, 2, out + n);
    n += 2;
  }
  if (timestamp_ms >= 0) {
    write_hex(static_cast<std::uint32_t>(timestamp_ms % 60000), 4, out + n);
    n += 4;
  }
  out[n++] = kCr;
  return n;
}

const char* to_string(ParseResult r) {
  switch (r) {
    case ParseResult::kOk: return "ok";
    case ParseResult::kNotAFrame: return "not a frame";
    case ParseResult::kBadLength: return "bad length";
    case ParseResult::kBadHex: return "bad hex digit";
    case ParseResult::kBadId: return "bad id";
    case ParseResult::kBadDlc: return "bad dlc";
  }
  return "invalid";
}

ParseResult parse_frame(const char* line, std::size_t len, CanFrame& frame, std::int32_t* timestamp_ms) {
  if (len == 0) return ParseResult::kNotAFrame;
  const char kind = line[0];
  if (kind != 't' && kind != 'T' && kind != 'r' && kind != 'R') return ParseResult::kNotAFrame;
  const bool extended = kind == 'T' || kind == 'R';
  const bool remote = kind == 'r' || kind == 'R';
  const std::size_t id_digits = extended ? 8 : 3;
  if (len < 1 + id_digits + 1) return ParseResult::kBadLength;
  std::uint32_t id = 0;
  if (!read_hex(line + 1, id_digits, id)) return ParseResult::kBadHex;
  if (id > (extended ? CanFrame::kMaxExtendedId : CanFrame::kMaxStandardId)) return ParseResult::kBadId;
  const char dlc_char = line[1 + id_digits];
  if (dlc_char < '0' || dlc_char > '9') return ParseResult::kBadHex;
  const auto dlc = static_cast<std::uint8_t>(dlc_char - '0');
  if (dlc > CanFrame::kMaxDlc) return ParseResult::kBadDlc;
  const std::size_t data_start = 2 + id_digits;
  const std::size_t data_digits = remote ? 0 : 2u * dlc;
  const std::size_t rest = len - data_start;
  if (rest != data_digits && rest != data_digits + 4) return ParseResult::kBadLength;
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.remote = remote;
  f.dlc = dlc;
  for (std::size_t i = 0; i < data_digits / 2; ++i) {
    std::uint32_t b = 0;
    if (!read_hex(line + data_start + 2 * i, 2, b)) return ParseResult::kBadHex;
    f.data[i] = static_cast<std::uint8_t>(b);
  }
  std::int32_t ts = -1;
  if (rest == data_digits + 4) {
    std::uint32_t t = 0;
    if (!read_hex(line + data_start + data_digits, 4, t)) return ParseResult::kBadHex;
    ts = static_cast<std::int32_t>(t);
  }
  frame = f;
  if (timestamp_ms != nullptr) *timestamp_ms = ts;
  return ParseResult::kOk;
}

bool SlcanLineAssembler::feed(char c) {
  if (complete_) {
    complete_ = false;
    fill_ = 0;
    length_ = 0;
    bel_ = false;
  }
  if (c == kCr || c == kBel) {
    if (overflow_) {  // the end of an overlong line: drop it whole
      overflow_ = false;
      ++overlong_;
      fill_ = 0;
      return false;
    }
    if (c == kBel && fill_ != 0) {
      // BEL inside a line: the adapter's error reply follows garbage; report the error alone.
      fill_ = 0;
    }
    length_ = fill_;
    buffer_[length_] = '\0';
    bel_ = c == kBel;
    complete_ = true;
    return true;
  }
  if (c == '\n' && fill_ == 0) return false;  // tolerate CR LF from terminal-style adapters
  if (overflow_) return false;
  if (fill_ == kMaxLine) {
    overflow_ = true;
    return false;
  }
  buffer_[fill_++] = c;
  return false;
}

}  // namespace ftskill::slcan
