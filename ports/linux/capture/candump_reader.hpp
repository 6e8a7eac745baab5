// ports/linux/capture/candump_reader.hpp — the can-utils log line format (host-only).
//
// One frame a line, as `candump -l` and python-can's CanutilsLogWriter write it:
//   (1700000000.123456) can0 123#DEADBEEF          classic data, 0..8 bytes, '.' between bytes allowed
//   (1700000000.123456) can0 1ABCDEF0#00 T         29-bit id (8 hex digits); optional direction R/T
//   (1700000000.123456) can0 123#R  /  123#R4      remote frame, optional requested length 0..8
//   (1700000000.123456) can0 123#1122334455667788_9  classic with a raw DLC 9..F (kept as len 8)
//   (1700000000.123456) can0 123##1<up to 64 bytes>  CAN FD; the digit after ## is the flags nibble
//   (1700000000.123456) can0 20000080#0000000000000000  error frame (CAN_ERR_FLAG 0x20000000 in an
//                                                      8-digit id): the id carries the error class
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

// Parses one line [begin, end) without its newline. On kFrame, `out` holds the frame (source, iface
// and record are left for the caller) and `iface` points into the line. Never reads outside the
// range. Cost: O(line length), no allocation.
CandumpLineResult parse_candump_line(const char* begin, const char* end, CaptureFrame& out, std::string_view& iface,
                                     CandumpLineError& error);

}  // namespace ftskill::capture
