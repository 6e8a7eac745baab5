// ports/linux/capture/frame_source.hpp — streaming readers of CAN capture files (host-only).
//
//   auto src = open_capture("shift.log", 0, issues);   // or "-" for stdin
//   CaptureFrame f;
//   while (src->next(f)) { ... }
//
// Formats, recognised from the first bytes (not the file name, so stdin works):
//   pcap    magic a1b2c3d4 / d4c3b2a1 (microseconds) or a1b23c4d / 4d3cb2a1 (nanoseconds), either
//           byte order; link type LINKTYPE_CAN_SOCKETCAN (227).
//   pcapng  section header 0a0d0d0a, either byte order per section; interfaces with link type 227
//           (others are skipped and reported once); enhanced, simple and obsolete packet blocks;
//           if_tsresol and if_tsoffset honoured.
//   candump anything else: can-utils log lines `(sec.frac) IFACE FRAME [R|T]` (see candump_reader).
// In LINKTYPE_CAN_SOCKETCAN the 32-bit id/flags word is big-endian whatever the file's byte order
// (as libpcap writes it); the flags are CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG. Link type 252
// (LINKTYPE_WIRESHARK_UPPER_PDU) is read too when its dissector tag is "can-hostendian" (id word
// little-endian) or "can-bigendian": that is what `tshark -r FILE.log -w FILE.pcap[ng]` writes.
//
// Guarantees: memory is one read buffer a source (1 MiB) plus its interface names, whatever the
// file size; a bad record is reported to the IssueLog and skipped; a truncated or unframeable
// binary file is reported with the byte offset where it stops being readable and ends the source;
// next() never throws for bad content. Only open_capture throws (CaptureOpenError) when the file
// cannot be opened.
// Cost: O(bytes) with one pass; candump about 10-20 ns a byte on this machine kind.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "capture/capture_frame.hpp"

namespace ftskill::capture {

// Buffered sequential reader over a file descriptor (a file or a pipe): constant memory.
class ByteInput {
 public:
  static constexpr std::size_t kBufferSize = 1u << 20;
  // capacity >= 256: the longest line or block this input can hold at once.
  ByteInput(int fd, bool owns_fd, std::size_t capacity = kBufferSize);
  ~ByteInput();
  ByteInput(const ByteInput&) = delete;
  ByteInput& operator=(const ByteInput&) = delete;

  std::size_t capacity() const { return cap_; }
  // Makes at least n bytes readable at data() (n <= capacity()); false when the input ends first
  // (then available() says how many there are).
  bool ensure(std::size_t n);
  const std::uint8_t* data() const { return buf_.get() + pos_; }
  std::size_t available() const { return end_ - pos_; }
  void consume(std::size_t n) { pos_ += n; offset_ += n; }
  // Bytes consumed since the start of the input.
  std::uint64_t offset() const { return offset_; }
  // Reads more data into the buffer, keeping the unconsumed part; false at end of input.
  bool refill();
  bool read_error() const { return read_error_; }

 private:
  int fd_;
  bool owns_;
  std::size_t cap_;
  std::unique_ptr<std::uint8_t[]> buf_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t offset_ = 0;
  bool eof_ = false;
  bool read_error_ = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame in file order; false at the end of the file (or where it stops being readable).
  virtual bool next(CaptureFrame& out) = 0;
  virtual const char* format() const = 0;
  // Name of interface `iface` of this source ("can0"; pcap files have one: the file's).
  virtual const std::string& interface_name(std::uint16_t iface) const = 0;
  // Bytes consumed so far, for progress lines.
  virtual std::uint64_t bytes_read() const = 0;
};

class CaptureOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Opens `path` ("-" is stdin) and picks the reader from its first bytes. `source` is stored in
// every frame. Issues found while reading go to `issues` (which must outlive the source).
std::unique_ptr<FrameSource> open_capture(const std::string& path, std::uint16_t source, IssueLog& issues);

// The same over an already open descriptor (tests, fuzzing): `name` is used in issue messages;
// `buffer` is the read buffer's size (lines longer than it are skipped as malformed).
std::unique_ptr<FrameSource> open_capture_fd(int fd, bool owns_fd, const std::string& name, std::uint16_t source,
                                             IssueLog& issues, std::size_t buffer = ByteInput::kBufferSize);

}  // namespace ftskill::capture
