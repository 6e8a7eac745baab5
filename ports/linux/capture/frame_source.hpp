// ports/linux/capture/frame_source.hpp — streaming readers of CAN capture files (host-only).
//
//   auto src = open_capture("shift.log", 0, issues);   // or "-" for stdin
//   CaptureFrame f;
//   while (src->next(f)) { ... }
//
// Formats, recognised from the first bytes (not the file name, so stdin works):
//   pcap    magic a1b2c3d4 / d4c3b2a1 (microseconds) or a1b23c4d / 4d3cb2a1 (nanoseconds), either
//           byte order; link types below.
//   pcapng  section header 0a0d0d0a, either byte order per section; interfaces with a link type
//           below (others are skipped and reported once); enhanced, simple and obsolete packet
//           blocks; if_tsresol and if_tsoffset honoured.
//   candump anything else: can-utils log lines `(sec.frac) IFACE FRAME [R|T]` and candump's screen
//           format with or without `-t a|A|d|z`, `-x`, `-a`, `-e` (see candump_reader).
// Link types:
//   227 LINKTYPE_CAN_SOCKETCAN: the 8-byte SocketCAN header (id/flags word, length, FD flags) and
//       the data. The id word is big-endian by the specification (libpcap writes it so); some
//       writers leave it in their own byte order (the file's). ReadOptions::id_order picks one or,
//       by default, detects it per file from its first kIdOrderProbe frames: the order in which
//       fewer frames look impossible (the error flag set, or a standard id with bits above 0x7FF)
//       wins, network order on a tie. The flags are CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG;
//       CANFD_FDF (0x04 in the FD flags), a length above 8 or a 72-byte record make it CAN FD.
//   113 LINKTYPE_LINUX_SLL and 276 LINUX_SLL2 (`tcpdump -i any`, Wireshark's "any"): a cooked
//       header, then for protocol ETH_P_CAN (0x000C) or ETH_P_CANFD (0x000D) the same SocketCAN
//       frame (id order as above; ETH_P_CANFD is CAN FD whatever the flags say); the packet type
//       "outgoing" gives Direction::kTransmitted, the others kReceived. Packets of other protocols
//       (IP and the like on other interfaces) are counted in notes(), not reported as issues.
//   252 LINKTYPE_WIRESHARK_UPPER_PDU, when its dissector tag is "can-hostendian" (id word
//       little-endian) or "can-bigendian": what `tshark -r FILE.log -w FILE.pcap[ng]` writes.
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

// How the id word of a SocketCAN header is stored (link types 227, 113, 276).
enum class SocketCanIdOrder : std::uint8_t {
  kAuto,     // detected per file (see above)
  kNetwork,  // big-endian, as the specification says
  kHost,     // the file's own byte order (pcap header, pcapng section)
};
// How candump's relative screen timestamps (`-td`/`-tz`) are read.
enum class RelativeTimes : std::uint8_t {
  kAuto,   // from the file: a value smaller than the one before in the first buffer means -td
  kDelta,  // -td: each value is the time since the line before
  kZero,   // -tz: each value is the time since the first frame
};
struct ReadOptions {
  SocketCanIdOrder id_order = SocketCanIdOrder::kAuto;
  RelativeTimes relative_times = RelativeTimes::kAuto;
};
// Frames an automatic byte-order detection looks at before it decides (fewer when the file has fewer).
constexpr std::size_t kIdOrderProbe = 64;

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
  // What the reader decided or skipped that is not a defect of the file ("screen format, -td
  // deltas", "SocketCAN id order: host (detected)", "12 packets of other protocols skipped").
  virtual std::vector<std::string> notes() const { return {}; }
};

class CaptureOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Opens `path` ("-" is stdin) and picks the reader from its first bytes. `source` is stored in
// every frame. Issues found while reading go to `issues` (which must outlive the source).
std::unique_ptr<FrameSource> open_capture(const std::string& path, std::uint16_t source, IssueLog& issues,
                                          const ReadOptions& options = {});

// The same over an already open descriptor (tests, fuzzing): `name` is used in issue messages;
// `buffer` is the read buffer's size (lines longer than it are skipped as malformed).
std::unique_ptr<FrameSource> open_capture_fd(int fd, bool owns_fd, const std::string& name, std::uint16_t source,
                                             IssueLog& issues, std::size_t buffer = ByteInput::kBufferSize,
                                             const ReadOptions& options = {});

}  // namespace ftskill::capture
