// drivers/slcan/slcan_codec.hpp — Lawicel SLCAN (CANUSB / CAN232) ASCII lines: format and parse.
//
// Line grammar (every line ends with CR, 0x0D; a lone BEL, 0x07, is an error reply):
//   tiiildd..[ssss]    standard data frame: 3 hex id (000-7FF), 1 dlc digit 0-8, 2 hex per byte,
//                      optional 4 hex timestamp (ms, wraps at 0xEA5F; adapter -> host with Z1)
//   Tiiiiiiiildd..     extended frame: 8 hex id (<= 1FFFFFFF)
//   riiil / Riiiiiiiil remote frames (no data)
//   z / Z              transmit acknowledgement for t / T (some adapters send a plain CR)
//   Sn O C V N F Zn    commands (see SlcanAdapter); Vhhss / Nxxxx / Fxx replies
// Hex digits are accepted in either case and written in upper case (as python-can does).
//
// SlcanLineAssembler collects bytes into lines without a heap: a line longer than kMaxLine is
// dropped whole (counted as overlong) and assembly restarts after its CR.
// Cost: O(line length) per call; no allocation. Board-capable (used by the QEMU image on a USART).
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/can_frame.hpp"

namespace ftskill::slcan {

constexpr char kCr = '\r';
constexpr char kBel = '\a';
// "T" + 8 id + 1 dlc + 16 data + 4 timestamp = 30 characters, without the CR.
constexpr std::size_t kMaxLine = 30;

// Lawicel S0..S8 bit rates (S7 is 800 kbit/s per Lawicel; python-can maps 750 kbit/s to it).
constexpr std::uint32_t kBitrates[9] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};
// The Sn digit of a bit rate, or -1 when it has none.
int bitrate_code(std::uint32_t bitrate);

// Writes the line for a frame, including the trailing CR, into out (capacity cap). With
// timestamp_ms >= 0 appends 4 hex digits (value mod 60000). Returns the length, or 0 when the
// frame is invalid (CanFrame::valid() false) or cap is too small (kMaxLine + 1 always suffices).
std::size_t format_frame(const CanFrame& frame, char* out, std::size_t cap, std::int32_t timestamp_ms = -1);

enum class ParseResult : std::uint8_t {
  kOk,
  kNotAFrame,    // first character is not t, T, r or R
  kBadLength,    // too short, too long, or characters after the data other than a 4-digit timestamp
  kBadHex,       // a non-hex character where a digit belongs
  kBadId,        // id beyond 7FF (t/r) or 1FFFFFFF (T/R)
  kBadDlc,       // dlc digit beyond 8
};
const char* to_string(ParseResult r);

// Parses one line without its CR. On kOk fills frame and, when present, *timestamp_ms (else -1).
ParseResult parse_frame(const char* line, std::size_t len, CanFrame& frame, std::int32_t* timestamp_ms = nullptr);

class SlcanLineAssembler {
 public:
  // Feed one byte. Returns true when a line is complete: line()/length() hold it without its
  // terminator; error_reply() tells whether the terminator was BEL (then length() is 0).
  bool feed(char c);
  const char* line() const { return buffer_; }
  std::size_t length() const { return length_; }
  bool error_reply() const { return bel_; }
  std::uint32_t overlong_lines() const { return overlong_; }

 private:
  char buffer_[kMaxLine + 1] = {};
  std::size_t length_ = 0;
  std::size_t fill_ = 0;
  bool bel_ = false;
  bool overflow_ = false;
  bool complete_ = false;
  std::uint32_t overlong_ = 0;
};

}  // namespace ftskill::slcan
