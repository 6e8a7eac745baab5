// ports/linux/capture/capture_frame.hpp — one CAN frame as a capture file carries it, and the
// record of what was wrong with the file (host-only).
//
// Every reader (candump log, pcap, pcapng) turns its records into CaptureFrame; the analyser never
// sees the file format. Times are nanoseconds since the Unix epoch as the capture gives them
// (candump: the printed seconds; pcap: the record header), not re-based.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform/can_frame.hpp"

namespace ftskill::capture {

enum class FrameKind : std::uint8_t { kData, kRemote, kError };
enum class Direction : std::uint8_t { kUnknown, kReceived, kTransmitted };

// SocketCAN error-frame classes (linux/can/error.h), carried in the id of an error frame.
namespace error_class {
constexpr std::uint32_t kTxTimeout = 0x001;
constexpr std::uint32_t kLostArbitration = 0x002;
constexpr std::uint32_t kController = 0x004;
constexpr std::uint32_t kProtocol = 0x008;
constexpr std::uint32_t kTransceiver = 0x010;
constexpr std::uint32_t kNoAck = 0x020;
constexpr std::uint32_t kBusOff = 0x040;
constexpr std::uint32_t kBusError = 0x080;
constexpr std::uint32_t kRestarted = 0x100;
constexpr std::uint32_t kCounters = 0x200;
}  // namespace error_class

struct CaptureFrame {
  static constexpr std::uint8_t kMaxData = 64;  // CAN FD

  std::int64_t time_ns = 0;
  std::uint32_t id = 0;          // 11 or 29 bits; for error frames the error class bits
  FrameKind kind = FrameKind::kData;
  Direction direction = Direction::kUnknown;
  bool extended = false;
  bool fd = false;
  std::uint8_t fd_flags = 0;     // CANFD_BRS 0x01, CANFD_ESI 0x02
  std::uint8_t len = 0;          // bytes carried; for a remote frame the requested length
  std::uint16_t source = 0;      // index of the input file
  std::uint16_t iface = 0;       // interface index within its source (see FrameSource::interface_name)
  std::uint64_t record = 0;      // line number (candump) or record number (pcap, pcapng), from 1
  std::uint8_t data[kMaxData] = {};
};

// What a reader found wrong. The reader always carries on with the next record when it can.
enum class IssueKind : std::uint8_t {
  kMalformed,           // a candump line or a pcap record that is not a frame (skipped)
  kTruncated,           // pcap/pcapng: the file ends inside a record
  kCorruptRecord,       // pcap/pcapng: an impossible length or block; the rest cannot be framed
  kUnsupportedLink,     // pcap/pcapng: a link type other than LINKTYPE_CAN_SOCKETCAN (227)
  kTimeBackwards,       // a record older than the one before it in the same file
  kUnreadable,          // the file could not be opened or read
};

const char* to_string(IssueKind k);

// The classic CAN frame a capture frame carries, for code that works on the platform's CanFrame
// (the protocol decoder, `ftskill can decode`): false, with `out` untouched, for an error frame, a
// CAN FD frame or a remote frame asking for more than 8 bytes. Time, source and direction are not
// part of a CanFrame.
bool to_can_frame(const CaptureFrame& in, CanFrame& out);

struct CaptureIssue {
  IssueKind kind;
  std::string file;
  std::uint64_t where = 0;   // line number (text) or byte offset (binary); 0 when not applicable
  bool where_is_line = true;
  std::string message;
};

// The issues of one run: every one is counted, the first `kept_limit` are kept with their text
// so memory stays bounded on a hopeless file.
class IssueLog {
 public:
  explicit IssueLog(std::size_t kept_limit = 200) : limit_(kept_limit) {}
  void add(IssueKind kind, const std::string& file, std::uint64_t where, bool where_is_line, std::string message);
  std::uint64_t total() const { return total_; }
  std::uint64_t count(IssueKind k) const { return counts_[static_cast<int>(k)]; }
  const std::vector<CaptureIssue>& kept() const { return kept_; }

 private:
  std::size_t limit_;
  std::uint64_t total_ = 0;
  std::uint64_t counts_[6] = {};
  std::vector<CaptureIssue> kept_;
};

}  // namespace ftskill::capture
