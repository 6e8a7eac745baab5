// ports/linux/capture/candump_reader.hpp — the lines can-utils' candump writes (host-only).
//
// The log format, one frame a line, as `candump -l`/`-L` and python-can's CanutilsLogWriter write it:
//   (1700000000.123456) can0 123#DEADBEEF          classic data, 0..8 bytes, '.' between bytes allowed
//   (1700000000.123456) can0 1ABCDEF0#00 T         29-bit id (8 hex digits); optional direction R/T
//   (1700000000.123456) can0 123#R  /  123#R4      remote frame, optional requested length 0..8
//   (1700000000.123456) can0 123#1122334455667788_9  classic with a raw DLC 9..F (kept as len 8)
//   (1700000000.123456) can0 123##1<up to 64 bytes>  CAN FD; the digit after ## is the flags nibble
//   (1700000000.123456) can0 20000080#0000000000000000  error frame (CAN_ERR_FLAG 0x20000000 in an
//                                                      8-digit id): the id carries the error class
// The screen format, what `candump can0` prints (lib.c sprint_long_canframe), with any runs of
// spaces and tabs between the fields:
//    can0  601   [8]  2B 17 10 00 00 00 00 00        classic: 3-digit id, [len], bytes
//    can0  18FEF100   [3]  11 22 33                  29-bit id (8 digits)
//    can0  123   [4]  remote request                 remote frame asking for 4 bytes
//    can0  123  [12]  00 11 ... BB                   CAN FD: the length has two digits
//    can0  123   {F}  00 11 22 33 44 55 66 77        classic with a raw DLC 9..F (`-8`)
//    can0  20000004   [8]  00 04 00 ...   ERRORFRAME error frame (`-e` adds tab-indented lines
//                                                    describing it: the reader skips them)
//    can0  RX B E  123  [12]  ...                    `-x`: direction RX/TX, CAN FD BRS and ESI
//    ... 'ascii'                                     `-a`: the ASCII column after the bytes
//    ... 10101010 ...                                `-B`: bytes in binary
// preceded by a timestamp with `-t`: `(1700000000.123456)` (-ta, absolute), `(2023-11-14
// 22:13:20.123456)` (-tA, local time), `(000.001234)` (-td, since the line before; -tz, since the
// first frame). The line parser reports what it read (CandumpLineForm); the reader turns relative
// and local times into capture times.
// Empty lines are skipped silently; anything else that does not match is an error naming the column.
// The timestamp may carry any number of fraction digits (nanoseconds are kept, more are dropped).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "capture/capture_frame.hpp"

namespace ftskill::capture {

struct CandumpLineError {
  std::size_t column = 0;       // 1-based column of the offending character
  const char* what = nullptr;   // static text
};

enum class CandumpLineResult { kFrame, kBlank, kError };

// How a parsed line was written.
struct CandumpLineForm {
  enum class Time : std::uint8_t {
    kGiven,      // a log line, or a screen line with `-ta`: time_ns is the capture time
    kRelative,   // a screen line with `-td` or `-tz` (fewer than 10 digits of seconds): time_ns is the printed value
    kLocalDate,  // a screen line with `-tA`: time_ns is the fraction; `date` the local date and time
    kNone,       // a screen line without timestamp: time_ns is 0
  };
  bool screen = false;
  Time time = Time::kGiven;
  const char* date = nullptr;  // kLocalDate: the 19 characters "YYYY-MM-DD HH:MM:SS" within the line
};

// Parses one line [begin, end) without its newline. On kFrame, `out` holds the frame (source, iface
// and record are left for the caller) and `iface` points into the line. Never reads outside the
// range. Cost: O(line length), no allocation.
CandumpLineResult parse_candump_line(const char* begin, const char* end, CaptureFrame& out, std::string_view& iface,
                                     CandumpLineError& error, CandumpLineForm& form);
// The same without the form (every time taken as given).
CandumpLineResult parse_candump_line(const char* begin, const char* end, CaptureFrame& out, std::string_view& iface,
                                     CandumpLineError& error);

}  // namespace ftskill::capture
