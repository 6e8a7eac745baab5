// ports/linux/capture/frame_source.cpp — streaming capture readers (see frame_source.hpp).
#include "capture/frame_source.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <string_view>

#include "capture/candump_reader.hpp"

namespace ftskill::capture {

bool to_can_frame(const CaptureFrame& in, CanFrame& out) {
  if (in.kind == FrameKind::kError || in.fd || in.len > CanFrame::kMaxDlc) return false;
  CanFrame f;
  f.id = in.id;
  f.extended = in.extended;
  f.remote = in.kind == FrameKind::kRemote;
  f.dlc = in.len;
  if (!f.remote) {
    for (std::uint8_t i = 0; i < in.len; ++i) f.data[i] = in.data[i];
  }
  out = f;
  return true;
}

const char* to_string(IssueKind k) {
  switch (k) {
    case IssueKind::kMalformed: return "malformed";
    case IssueKind::kTruncated: return "truncated";
    case IssueKind::kCorruptRecord: return "corrupt";
    case IssueKind::kUnsupportedLink: return "unsupported_link_type";
    case IssueKind::kTimeBackwards: return "time_backwards";
    case IssueKind::kUnreadable: return "unreadable";
  }
  return "unknown";
}

void IssueLog::add(IssueKind kind, const std::string& file, std::uint64_t where, bool where_is_line,
                   std::string message) {
  ++total_;
  ++counts_[static_cast<int>(kind)];
  if (kept_.size() < limit_) kept_.push_back({kind, file, where, where_is_line, std::move(message)});
}

// ---------------------------------------------------------------------------------------------
ByteInput::ByteInput(int fd, bool owns_fd, std::size_t capacity)
    : fd_(fd), owns_(owns_fd), cap_(capacity < 256 ? 256 : capacity), buf_(new std::uint8_t[cap_]) {}
ByteInput::~ByteInput() {
  if (owns_ && fd_ >= 0) ::close(fd_);
}

bool ByteInput::refill() {
  if (eof_) return false;
  if (pos_ > 0) {
    std::memmove(buf_.get(), buf_.get() + pos_, end_ - pos_);
    end_ -= pos_;
    pos_ = 0;
  }
  if (end_ == cap_) return true;  // full: the caller has what fits
  for (;;) {
    const ssize_t n = ::read(fd_, buf_.get() + end_, cap_ - end_);
    if (n > 0) {
      end_ += static_cast<std::size_t>(n);
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) read_error_ = true;
    eof_ = true;
    return false;
  }
}

bool ByteInput::ensure(std::size_t n) {
  if (n > cap_) return false;
  while (available() < n) {
    if (!refill()) return false;
  }
  return true;
}

namespace {

std::uint16_t rd16(const std::uint8_t* p, bool big) {
  return big ? static_cast<std::uint16_t>(p[0] << 8 | p[1]) : static_cast<std::uint16_t>(p[1] << 8 | p[0]);
}
std::uint32_t rd32(const std::uint8_t* p, bool big) {
  return big ? (std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3])
             : (std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0]);
}

// Shared by the readers: file name, issue log, time order check.
class SourceBase : public FrameSource {
 public:
  SourceBase(std::unique_ptr<ByteInput> in, std::string name, std::uint16_t source, IssueLog& issues)
      : in_(std::move(in)), name_(std::move(name)), source_(source), issues_(issues) {}
  std::uint64_t bytes_read() const override { return in_->offset(); }

 protected:
  void issue(IssueKind k, std::uint64_t where, bool is_line, std::string msg) {
    issues_.add(k, name_, where, is_line, std::move(msg));
  }
  // Flags a record older than its predecessor (it is still delivered).
  void check_order(const CaptureFrame& f, std::uint64_t where, bool is_line) {
    if (have_last_ && f.time_ns < last_ns_) {
      issue(IssueKind::kTimeBackwards, where, is_line,
            "timestamp goes backwards by " + std::to_string(static_cast<double>(last_ns_ - f.time_ns) * 1e-9) + " s");
    }
    have_last_ = true;
    last_ns_ = f.time_ns;
  }
  void finish_read_error() {
    if (in_->read_error()) issue(IssueKind::kUnreadable, in_->offset(), false, std::string("read error: ") + std::strerror(errno));
  }

  std::unique_ptr<ByteInput> in_;
  std::string name_;
  std::uint16_t source_;
  IssueLog& issues_;
  bool have_last_ = false;
  std::int64_t last_ns_ = 0;
};

// ---------------------------------------------------------------------------------------------
class CandumpSource final : public SourceBase {
 public:
  CandumpSource(std::unique_ptr<ByteInput> in, std::string name, std::uint16_t source, IssueLog& issues,
                RelativeTimes relative)
      : SourceBase(std::move(in), std::move(name), source, issues), relative_(relative) {
    screen_ = first_line_is_screen();
  }
  // "candump" for the log format, "candump-screen" when the first frame line is in the screen format.
  const char* format() const override { return screen_ ? "candump-screen" : "candump"; }
  const std::string& interface_name(std::uint16_t i) const override { return names_.at(i); }
  std::vector<std::string> notes() const override {
    std::vector<std::string> n;
    if (screen_lines_ > 0) {
      static const char* const kTimes[] = {"absolute times (-ta)", "times relative to the line before (-td)",
                                           "times from the first frame (-tz)", "local date and time (-tA)",
                                           "no timestamps: every frame at time 0"};
      std::string t;
      for (int k = 0; k < 5; ++k) {
        if (time_forms_ & (1u << k)) t += std::string(t.empty() ? "" : ", ") + kTimes[k];
      }
      n.push_back(std::to_string(screen_lines_) + " lines in candump's screen format, " + t);
    }
    if (detail_lines_ > 0) n.push_back(std::to_string(detail_lines_) + " lines describing error frames (-e) skipped");
    return n;
  }

  bool next(CaptureFrame& out) override {
    for (;;) {
      const char* line = nullptr;
      std::size_t len = 0;
      if (!next_line(line, len)) {
        finish_read_error();
        return false;
      }
      ++line_no_;
      // candump -e: the lines after an error frame describe it, each starting with a tab.
      if (after_error_ && len > 0 && line[0] == '\t') {
        ++detail_lines_;
        continue;
      }
      std::string_view iface;
      CandumpLineError err;
      CandumpLineForm form;
      const CandumpLineResult r = parse_candump_line(line, line + len, out, iface, err, form);
      if (r == CandumpLineResult::kBlank) continue;
      after_error_ = false;
      if (r == CandumpLineResult::kError) {
        issue(IssueKind::kMalformed, line_no_, true,
              "column " + std::to_string(err.column) + ": " + err.what + ": '" + printable(line, len) + "'");
        continue;
      }
      if (form.screen) {
        ++screen_lines_;
        if (!screen_time(out, form, line, len)) continue;
      }
      after_error_ = out.kind == FrameKind::kError;
      out.source = source_;
      out.iface = intern(iface);
      out.record = line_no_;
      check_order(out, line_no_, true);
      return true;
    }
  }

 private:
  // The capture time of a screen line; false (reported) when a local date cannot be converted.
  bool screen_time(CaptureFrame& out, const CandumpLineForm& form, const char* line, std::size_t len) {
    switch (form.time) {
      case CandumpLineForm::Time::kGiven:
        time_forms_ |= 1u;
        return true;
      case CandumpLineForm::Time::kRelative:
        if (relative_ == RelativeTimes::kAuto) relative_ = looks_like_deltas(out.time_ns) ? RelativeTimes::kDelta : RelativeTimes::kZero;
        if (relative_ == RelativeTimes::kDelta) {
          time_forms_ |= 2u;
          delta_sum_ns_ += out.time_ns;
          out.time_ns = delta_sum_ns_;
        } else {
          time_forms_ |= 4u;
        }
        return true;
      case CandumpLineForm::Time::kLocalDate: {
        time_forms_ |= 8u;
        if (std::memcmp(date_key_, form.date, 19) != 0) {
          std::tm tm{};
          tm.tm_year = std::atoi(form.date) - 1900;
          tm.tm_mon = std::atoi(form.date + 5) - 1;
          tm.tm_mday = std::atoi(form.date + 8);
          tm.tm_hour = std::atoi(form.date + 11);
          tm.tm_min = std::atoi(form.date + 14);
          tm.tm_sec = std::atoi(form.date + 17);
          tm.tm_isdst = -1;
          const std::time_t t = std::mktime(&tm);
          // int64 nanoseconds end in the year 2262 (found by fuzz_candump: a date in the year 6728).
          if (t == static_cast<std::time_t>(-1) || t < 0 || t > static_cast<std::time_t>(9223372035LL)) {
            issue(IssueKind::kMalformed, line_no_, true, "date and time out of range: '" + printable(line, len) + "'");
            return false;
          }
          std::memcpy(date_key_, form.date, 19);
          date_seconds_ = static_cast<std::int64_t>(t);
        }
        out.time_ns += date_seconds_ * 1000000000LL;
        return true;
      }
      case CandumpLineForm::Time::kNone:
        time_forms_ |= 16u;
        return true;
    }
    return true;
  }

  // The form of the first line in the buffer that is a frame (of the first 64 lines).
  bool first_line_is_screen() const {
    const char* p = reinterpret_cast<const char*>(in_->data());
    const char* const end = p + in_->available();
    for (int k = 0; k < 64 && p < end; ++k) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      const char* le = nl ? nl : end;
      CaptureFrame f;
      std::string_view iface;
      CandumpLineError err;
      CandumpLineForm form;
      if (parse_candump_line(p, le, f, iface, err, form) == CandumpLineResult::kFrame) return form.screen;
      p = nl ? nl + 1 : end;
    }
    return false;
  }

  // -td or -tz? Both start at 0; -tz never goes down. Looks at the screen timestamps still in the
  // buffer after the first one (up to the buffer's size, about 20,000 lines).
  bool looks_like_deltas(std::int64_t first_ns) const {
    const char* p = reinterpret_cast<const char*>(in_->data());
    const char* const end = p + in_->available();
    std::int64_t last = first_ns;
    while (p < end) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      const char* le = nl ? nl : end;
      const char* q = p;
      while (q < le && (*q == ' ' || *q == '\t')) ++q;
      if (q < le && *q == '(') {
        ++q;
        std::int64_t sec = 0, ns = 0;
        int digits = 0, frac = 0;
        while (q < le && *q >= '0' && *q <= '9' && digits < 10) sec = sec * 10 + (*q++ - '0'), ++digits;
        if (q < le && *q == '.') {
          ++q;
          while (q < le && *q >= '0' && *q <= '9') {
            if (frac < 9) ns = ns * 10 + (*q - '0');
            ++frac;
            ++q;
          }
        }
        for (int i = frac; i < 9; ++i) ns *= 10;
        if (digits > 0 && digits < 10 && q < le && *q == ')') {
          const std::int64_t t = sec * 1000000000LL + ns;
          if (t < last) return true;
          last = t;
        }
      }
      p = nl ? nl + 1 : end;
    }
    return false;
  }

  static std::string printable(const char* p, std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n && i < 80; ++i) s += (p[i] >= 32 && p[i] < 127) ? p[i] : '?';
    if (n > 80) s += "...";
    return s;
  }

  // The next line without its '\n'. A line longer than the buffer is reported and skipped.
  bool next_line(const char*& line, std::size_t& len) {
    for (;;) {
      const auto* start = reinterpret_cast<const char*>(in_->data());
      const std::size_t avail = in_->available();
      const void* nl = avail ? std::memchr(start, '\n', avail) : nullptr;
      if (nl != nullptr) {
        len = static_cast<std::size_t>(static_cast<const char*>(nl) - start);
        line = start;
        in_->consume(len + 1);
        return true;
      }
      if (avail == in_->capacity()) {  // no newline in a full buffer
        ++line_no_;
        issue(IssueKind::kMalformed, line_no_, true, "line longer than " + std::to_string(in_->capacity()) + " bytes skipped");
        in_->consume(avail);
        skip_rest_of_line();
        continue;
      }
      if (!in_->refill()) {
        if (in_->available() == 0) return false;
        line = reinterpret_cast<const char*>(in_->data());
        len = in_->available();
        in_->consume(len);
        return true;
      }
    }
  }
  void skip_rest_of_line() {
    for (;;) {
      if (in_->available() == 0 && !in_->refill()) return;
      const void* nl = std::memchr(in_->data(), '\n', in_->available());
      if (nl != nullptr) {
        in_->consume(static_cast<std::size_t>(static_cast<const std::uint8_t*>(nl) - in_->data()) + 1);
        return;
      }
      in_->consume(in_->available());
    }
  }
  std::uint16_t intern(std::string_view name) {
    if (last_ < names_.size() && names_[last_] == name) return static_cast<std::uint16_t>(last_);
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == name) {
        last_ = i;
        return static_cast<std::uint16_t>(i);
      }
    }
    if (names_.size() >= kMaxInterfaces) {  // bounded: later names share the last slot
      return static_cast<std::uint16_t>(kMaxInterfaces - 1);
    }
    names_.emplace_back(name);
    if (names_.size() == kMaxInterfaces) names_.back() = "(other)";
    last_ = names_.size() - 1;
    return static_cast<std::uint16_t>(last_);
  }

  static constexpr std::size_t kMaxInterfaces = 64;
  std::vector<std::string> names_;
  std::size_t last_ = 0;
  std::uint64_t line_no_ = 0;
  RelativeTimes relative_;
  std::int64_t delta_sum_ns_ = 0;
  char date_key_[19] = {};
  std::int64_t date_seconds_ = 0;
  std::uint64_t screen_lines_ = 0, detail_lines_ = 0;
  unsigned time_forms_ = 0;
  bool after_error_ = false, screen_ = false;
};

// ---------------------------------------------------------------------------------------------
constexpr std::uint32_t kCanEff = 0x80000000u, kCanRtr = 0x40000000u, kCanErr = 0x20000000u;

// The 8-byte SocketCAN header + data (LINKTYPE_CAN_SOCKETCAN and the cooked link types), the id
// word read little-endian when `little`. Returns null or what is wrong; `implausible` says whether
// the id word looks like one read in the wrong byte order (see frame_source.hpp).
inline bool implausible_id_word(std::uint32_t word) {
  return (word & kCanErr) != 0 || ((word & kCanEff) == 0 && (word & 0x1FFFF800u) != 0);
}
inline const char* decode_socketcan(const std::uint8_t* p, std::size_t caplen, CaptureFrame& f, bool little,
                                    bool force_fd, bool* implausible = nullptr) {
  if (caplen < 8) return "record shorter than the 8-byte SocketCAN header";
  const std::uint32_t word = little ? rd32(p, false) : rd32(p, true);
  if (implausible != nullptr) *implausible = implausible_id_word(word);
  const std::uint8_t len = p[4];
  const std::uint8_t flags = p[5];
  f.fd = force_fd || (flags & 0x04u) != 0 || len > 8 || caplen == 72;
  f.fd_flags = flags & 0x03u;
  f.extended = (word & kCanEff) != 0;
  f.kind = (word & kCanErr) ? FrameKind::kError : (word & kCanRtr) ? FrameKind::kRemote : FrameKind::kData;
  f.id = word & (f.extended || f.kind == FrameKind::kError ? 0x1FFFFFFFu : 0x7FFu);
  if (f.kind == FrameKind::kError) f.extended = false;
  if (len > CaptureFrame::kMaxData) return "data length above 64";
  if (!f.fd && len > 8) return "classic frame with more than 8 data bytes";
  f.len = len;
  if (f.kind == FrameKind::kRemote) return nullptr;
  if (static_cast<std::size_t>(len) + 8 > caplen) return "record holds fewer data bytes than its length says";
  std::memcpy(f.data, p + 8, len);
  return nullptr;
}

constexpr std::uint32_t kLinkSocketCan = 227;
constexpr std::uint32_t kLinkUpperPdu = 252;  // LINKTYPE_WIRESHARK_UPPER_PDU: what tshark writes for candump input
constexpr std::uint32_t kLinkSll = 113;       // LINKTYPE_LINUX_SLL
constexpr std::uint32_t kLinkSll2 = 276;      // LINKTYPE_LINUX_SLL2
bool link_supported(std::uint32_t link) {
  return link == kLinkSocketCan || link == kLinkUpperPdu || link == kLinkSll || link == kLinkSll2;
}
const char* link_name(std::uint32_t link) {
  switch (link) {
    case kLinkSocketCan: return "LINKTYPE_CAN_SOCKETCAN";
    case kLinkUpperPdu: return "LINKTYPE_WIRESHARK_UPPER_PDU";
    case kLinkSll: return "LINKTYPE_LINUX_SLL";
    case kLinkSll2: return "LINKTYPE_LINUX_SLL2";
    default: return "";
  }
}
constexpr const char* kSupportedLinks = "not one of 227 (CAN_SOCKETCAN), 113 (LINUX_SLL), 276 (LINUX_SLL2), 252 (UPPER_PDU)";

// LINKTYPE_WIRESHARK_UPPER_PDU: tags (type u16 BE, length u16 BE, value), tag 0 ends them; tag 12
// names the dissector of the payload: "can-hostendian" (SocketCAN header with the id word in the
// writer's byte order, taken as little-endian) or "can-bigendian".
const char* decode_upper_pdu(const std::uint8_t* p, std::size_t caplen, CaptureFrame& f) {
  std::size_t o = 0;
  bool little = false, known = false;
  for (;;) {
    if (o + 4 > caplen) return "exported-PDU tags run past the record";
    const std::uint16_t type = rd16(p + o, true), len = rd16(p + o + 2, true);
    o += 4;
    if (type == 0) break;
    if (o + len > caplen) return "exported-PDU tag runs past the record";
    if (type == 12) {
      const std::string_view name(reinterpret_cast<const char*>(p + o), strnlen(reinterpret_cast<const char*>(p + o), len));
      if (name == "can-hostendian") little = known = true;
      else if (name == "can-bigendian") known = true;
      else return "exported PDU for a dissector other than can-hostendian/can-bigendian";
    }
    o += len;
  }
  if (!known) return "exported PDU without a CAN dissector name";
  return decode_socketcan(p + o, caplen - o, f, little, false);
}

// The cooked headers of LINKTYPE_LINUX_SLL (16 bytes) and LINUX_SLL2 (20 bytes), all fields
// big-endian. kCan/kCanFd: a SocketCAN frame follows at `offset`.
enum class Cooked { kCan, kCanFd, kOther, kShort };
Cooked cooked_header(std::uint32_t link, const std::uint8_t* p, std::size_t caplen, std::size_t& offset, Direction& dir) {
  constexpr std::uint16_t kEthPCan = 0x000C, kEthPCanFd = 0x000D;
  constexpr unsigned kPacketOutgoing = 4;
  std::uint16_t protocol = 0;
  unsigned packet_type = 0;
  if (link == kLinkSll) {
    if (caplen < 16) return Cooked::kShort;
    packet_type = rd16(p, true);
    protocol = rd16(p + 14, true);
    offset = 16;
  } else {
    if (caplen < 20) return Cooked::kShort;
    protocol = rd16(p, true);
    packet_type = p[10];
    offset = 20;
  }
  dir = packet_type == kPacketOutgoing ? Direction::kTransmitted : Direction::kReceived;
  if (protocol == kEthPCan) return Cooked::kCan;
  if (protocol == kEthPCanFd) return Cooked::kCanFd;
  return Cooked::kOther;
}

// What a binary reader knows of a record besides its payload.
struct RecordMeta {
  std::int64_t time_ns = 0;
  std::uint64_t record = 0;  // record (pcap) or packet (pcapng) number
  std::uint64_t at = 0;      // byte offset of the record
  std::uint16_t iface = 0;
  bool file_big = false;     // the byte order of the file (pcapng: of the section) holding it
};

// The part pcap and pcapng share: decoding a record of a supported link type, and the detection of
// the SocketCAN id order, which holds the first kIdOrderProbe frames until it has decided.
class BinarySource : public SourceBase {
 public:
  BinarySource(std::unique_ptr<ByteInput> in, std::string name, std::uint16_t source, IssueLog& issues,
               SocketCanIdOrder order, const char* record_word)
      : SourceBase(std::move(in), std::move(name), source, issues), order_(order), word_(record_word) {
    decided_ = order != SocketCanIdOrder::kAuto;
  }
  std::vector<std::string> notes() const override {
    std::vector<std::string> n;
    if (socketcan_frames_ > 0) {
      std::string t = std::string("SocketCAN id word in ") +
                      (order_ == SocketCanIdOrder::kHost ? "the file's byte order (host)" : "network byte order");
      if (!host_differs_) {
        t += " (the file is big-endian: both orders agree)";
      } else if (probed_ > 0) {
        t += " (detected from " + std::to_string(probed_) + " frames: " + std::to_string(implausible_[0]) +
             " impossible in network order, " + std::to_string(implausible_[1]) + " in host order)";
      } else {
        t += " (as --socketcan-id-order says)";
      }
      n.push_back(t);
    }
    if (other_packets_ > 0) n.push_back(std::to_string(other_packets_) + " packets of other protocols than CAN skipped");
    return n;
  }

 protected:
  enum class Delivery { kFrame, kHeld, kDropped };

 public:
  // The held frames first, then the file's records.
  bool next(CaptureFrame& out) final {
    for (;;) {
      if (pop_held(out)) return true;
      if (done_) {
        if (settle()) continue;
        return false;
      }
      if (read_one(out)) return true;
    }
  }

 protected:

  // Decodes one record of link type `link` into `out` (kFrame), or holds it while the id order is
  // still open (kHeld), or reports and drops it (kDropped).
  Delivery deliver(std::uint32_t link, const std::uint8_t* p, std::size_t caplen, const RecordMeta& meta,
                   CaptureFrame& out) {
    const bool steady = decided_ && held_.empty();  // one decoding straight into `out`, nothing held
    if (link == kLinkUpperPdu) {
      if (steady) return settle_one(decode_upper_pdu(p, caplen, out), out, meta, Direction::kUnknown);
      Held& h = hold(meta, Direction::kUnknown);
      h.bad[0] = h.bad[1] = decode_upper_pdu(p, caplen, h.frame[0]);
      h.frame[1] = h.frame[0];
      if (pending_decision_) decide();
      return Delivery::kHeld;
    }
    Direction dir = Direction::kUnknown;
    bool force_fd = false;
    if (link == kLinkSll || link == kLinkSll2) {
      std::size_t off = 0;
      const Cooked c = cooked_header(link, p, caplen, off, dir);
      if (c == Cooked::kShort) {
        report(meta, "shorter than its cooked (SLL) header");
        return Delivery::kDropped;
      }
      if (c == Cooked::kOther) {
        ++other_packets_;
        return Delivery::kDropped;
      }
      force_fd = c == Cooked::kCanFd;
      p += off;
      caplen -= off;
    }
    ++socketcan_frames_;
    const bool host_little = !meta.file_big;
    host_differs_ = host_differs_ || host_little;
    bool imp[2] = {false, false};
    if (steady) {
      const bool little = order_ == SocketCanIdOrder::kHost && host_little;
      return settle_one(decode_socketcan(p, caplen, out, little, force_fd), out, meta, dir);
    }
    Held& h = hold(meta, dir);
    h.bad[0] = decode_socketcan(p, caplen, h.frame[0], false, force_fd, &imp[0]);
    h.bad[1] = host_little ? decode_socketcan(p, caplen, h.frame[1], true, force_fd, &imp[1]) : h.bad[0];
    if (!host_little) h.frame[1] = h.frame[0];
    if (!decided_) {  // a big-endian file has one order: both counts agree, a tie goes to network
      implausible_[0] += imp[0] ? 1u : 0u;
      implausible_[1] += (host_little ? imp[1] : imp[0]) ? 1u : 0u;
    }
    if (pending_decision_) decide();
    return Delivery::kHeld;
  }

  // A held frame once the order is decided (the held records that were bad are reported here).
  bool pop_held(CaptureFrame& out) {
    while (!held_.empty() && decided_) {
      const Held h = held_.front();
      held_.pop_front();
      const int k = order_ == SocketCanIdOrder::kHost ? 1 : 0;
      if (h.bad[k] != nullptr) {
        report(h.meta, h.bad[k]);
        continue;
      }
      out = h.frame[k];
      finish(out, h.meta, h.direction);
      return true;
    }
    return false;
  }
  // At the end of the file: decides on what is held; true when frames are waiting.
  bool settle() {
    if (!decided_ && !held_.empty()) decide();
    return !held_.empty();
  }
  bool ready_held() const { return decided_ && !held_.empty(); }

  // Reads records until one is delivered (true), frames are held and ready, or the file ends
  // (then done_ is set).
  virtual bool read_one(CaptureFrame& out) = 0;
  bool done_ = false;
  // The steady state of LINKTYPE_CAN_SOCKETCAN: decided, nothing held. Then a reader may decode
  // a record itself (fast_socketcan) instead of going through deliver().
  bool steady() const { return decided_ && held_.empty(); }
  // Decodes a 227 record straight into `out` in the decided order; false (reported) when bad.
  bool fast_socketcan(const std::uint8_t* p, std::size_t caplen, bool file_big, std::int64_t time_ns,
                      std::uint64_t record, std::uint64_t at, std::uint16_t iface, CaptureFrame& out) {
    ++socketcan_frames_;
    host_differs_ = host_differs_ || !file_big;
    const char* bad = decode_socketcan(p, caplen, out, order_ == SocketCanIdOrder::kHost && !file_big, false);
    if (bad != nullptr) {
      issue(IssueKind::kMalformed, at, false, std::string(word_) + " " + std::to_string(record) + ": " + bad);
      return false;
    }
    out.time_ns = time_ns;
    out.direction = Direction::kUnknown;
    out.source = source_;
    out.iface = iface;
    out.record = record;
    check_order(out, at, false);
    return true;
  }

 private:
  struct Held {
    CaptureFrame frame[2];  // read in network order, in the file's order
    const char* bad[2] = {nullptr, nullptr};
    RecordMeta meta;
    Direction direction = Direction::kUnknown;
  };
  // Every record held while undecided counts towards the probe, so at most kIdOrderProbe are held.
  Held& hold(const RecordMeta& meta, Direction dir) {
    if (!decided_ && ++probed_ >= kIdOrderProbe) pending_decision_ = true;
    held_.emplace_back();
    held_.back().meta = meta;
    held_.back().direction = dir;
    return held_.back();
  }
  Delivery settle_one(const char* bad, CaptureFrame& out, const RecordMeta& meta, Direction dir) {
    if (bad != nullptr) {
      report(meta, bad);
      return Delivery::kDropped;
    }
    finish(out, meta, dir);
    return Delivery::kFrame;
  }
  void decide() {
    order_ = implausible_[1] < implausible_[0] ? SocketCanIdOrder::kHost : SocketCanIdOrder::kNetwork;
    decided_ = true;
  }
  void report(const RecordMeta& m, const char* bad) {
    issue(IssueKind::kMalformed, m.at, false, std::string(word_) + " " + std::to_string(m.record) + ": " + bad);
  }
  void finish(CaptureFrame& out, const RecordMeta& m, Direction dir) {
    out.time_ns = m.time_ns;
    out.direction = dir;
    out.source = source_;
    out.iface = m.iface;
    out.record = m.record;
    check_order(out, m.at, false);
  }

  SocketCanIdOrder order_;
  const char* word_;
  bool decided_ = false, host_differs_ = false, pending_decision_ = false;
  std::deque<Held> held_;
  std::uint64_t probed_ = 0, implausible_[2] = {0, 0};
  std::uint64_t socketcan_frames_ = 0, other_packets_ = 0;
};

class PcapSource final : public BinarySource {
 public:
  PcapSource(std::unique_ptr<ByteInput> in, std::string name, std::uint16_t source, IssueLog& issues, SocketCanIdOrder order)
      : BinarySource(std::move(in), std::move(name), source, issues, order, "record") {
    const std::uint8_t* h = in_->data();
    const std::uint32_t magic = rd32(h, false);
    big_ = (magic == 0xD4C3B2A1u || magic == 0x4D3CB2A1u);
    const std::uint32_t m = rd32(h, big_);
    nanos_ = (m == 0xA1B23C4Du);
    snaplen_ = rd32(h + 16, big_);
    link_ = rd32(h + 20, big_) & 0x0FFFFFFu;
    in_->consume(24);
    if (!link_supported(link_)) {
      issue(IssueKind::kUnsupportedLink, 20, false,
            "link type " + std::to_string(link_) + " is " + kSupportedLinks + "; file skipped");
      done_ = true;
    }
  }
  const char* format() const override { return "pcap"; }
  const std::string& interface_name(std::uint16_t) const override { return iface_; }
  std::vector<std::string> notes() const override {
    std::vector<std::string> n = BinarySource::notes();
    if (link_supported(link_)) n.insert(n.begin(), std::string("link type ") + std::to_string(link_) + " (" + link_name(link_) + ")");
    return n;
  }

 private:
  bool read_one(CaptureFrame& out) override {
    while (!done_ && !ready_held()) {
      const std::uint64_t at = in_->offset();
      if (!in_->ensure(16)) {
        if (in_->available() > 0) {
          issue(IssueKind::kTruncated, at, false,
                "file ends inside the header of record " + std::to_string(record_ + 1) + " at byte " +
                    std::to_string(at + in_->available()));
        }
        finish_read_error();
        done_ = true;
        return false;
      }
      const std::uint8_t* h = in_->data();
      const std::uint32_t sec = rd32(h, big_), frac = rd32(h + 4, big_), incl = rd32(h + 8, big_);
      ++record_;
      if (incl > 262144u || 16 + incl > in_->capacity()) {
        issue(IssueKind::kCorruptRecord, at, false,
              "record " + std::to_string(record_) + " claims " + std::to_string(incl) +
                  " bytes; the rest of the file cannot be framed");
        done_ = true;
        return false;
      }
      if (!in_->ensure(16 + incl)) {
        issue(IssueKind::kTruncated, at, false,
              "file ends inside record " + std::to_string(record_) + " (needs " + std::to_string(incl) +
                  " bytes, " + std::to_string(in_->available() - 16) + " left) at byte " +
                  std::to_string(at + in_->available()));
        finish_read_error();
        done_ = true;
        return false;
      }
      const std::int64_t t = static_cast<std::int64_t>(sec) * 1000000000LL + static_cast<std::int64_t>(frac) * (nanos_ ? 1 : 1000);
      if (link_ == kLinkSocketCan && steady()) {
        const bool got = fast_socketcan(in_->data() + 16, incl, big_, t, record_, at, 0, out);
        in_->consume(16 + incl);
        if (got) return true;
        continue;
      }
      RecordMeta meta;
      meta.time_ns = t;
      meta.record = record_;
      meta.at = at;
      meta.file_big = big_;
      const Delivery d = deliver(link_, in_->data() + 16, incl, meta, out);
      in_->consume(16 + incl);
      if (d == Delivery::kFrame) return true;
    }
    return false;
  }

  bool big_ = false, nanos_ = false;
  std::uint32_t snaplen_ = 0, link_ = 0;
  std::uint64_t record_ = 0;
  std::string iface_ = "pcap";
};

// ---------------------------------------------------------------------------------------------
class PcapngSource final : public BinarySource {
 public:
  PcapngSource(std::unique_ptr<ByteInput> in, std::string name, std::uint16_t source, IssueLog& issues, SocketCanIdOrder order)
      : BinarySource(std::move(in), std::move(name), source, issues, order, "packet") {}
  const char* format() const override { return "pcapng"; }
  const std::string& interface_name(std::uint16_t i) const override { return i < names_.size() ? names_[i] : unknown_; }

 private:
  bool read_one(CaptureFrame& out) override {  // block by block
    while (!done_ && !ready_held()) {
      const std::uint64_t at = in_->offset();
      if (!in_->ensure(12)) {
        if (in_->available() > 0) truncated(at, "a block header");
        finish_read_error();
        done_ = true;
        return false;
      }
      const std::uint8_t* b = in_->data();
      std::uint32_t type = rd32(b, big_);
      if (rd32(b, false) == 0x0A0D0D0Au) {  // section header: sets the byte order
        const std::uint32_t bom = rd32(b + 8, false);
        if (bom == 0x1A2B3C4Du) big_ = false;
        else if (bom == 0x4D3C2B1Au) big_ = true;
        else return corrupt(at, "section header with a bad byte-order magic");
        type = 0x0A0D0D0Au;
        section_base_ = static_cast<std::uint16_t>(names_.size());
        links_in_section_ = 0;
      }
      const std::uint32_t total = rd32(b + 4, big_);
      if (total < 12 || total % 4 != 0) return corrupt(at, "block length " + std::to_string(total) + " is invalid");
      ++block_;
      if (total > in_->capacity()) {  // too big for a CAN packet: skip it in pieces
        if (type == 6 || type == 3 || type == 2) return corrupt(at, "packet block of " + std::to_string(total) + " bytes");
        if (!skip(total)) return truncated(at, "a block");
        continue;
      }
      if (!in_->ensure(total)) return truncated(at, "block " + std::to_string(block_));
      const std::uint8_t* body = in_->data() + 8;
      const std::size_t body_len = total - 12;
      bool got = false;
      if (type == 1) {
        interface_block(body, body_len, at);
      } else if (type == 6 && body_len >= 20) {
        got = packet(rd32(body, big_), rd32(body + 4, big_), rd32(body + 8, big_), rd32(body + 12, big_), body + 20,
                     body_len - 20, at, out, true);
      } else if (type == 2 && body_len >= 20) {
        got = packet(rd16(body, big_), rd32(body + 4, big_), rd32(body + 8, big_), rd32(body + 12, big_), body + 20,
                     body_len - 20, at, out, true);
      } else if (type == 3 && body_len >= 4) {
        const std::uint32_t orig = rd32(body, big_);
        got = packet(0, 0, 0, orig < body_len - 4 ? orig : static_cast<std::uint32_t>(body_len - 4), body + 4,
                     body_len - 4, at, out, false);
      } else if (type == 6 || type == 2 || type == 3) {
        issue(IssueKind::kMalformed, at, false, "packet block " + std::to_string(block_) + " too short");
      }
      in_->consume(total);
      if (got) return true;
    }
    return false;
  }

  struct Iface {
    std::uint16_t link = 0;
    bool decimal = true;
    std::uint8_t resol = 6;
    std::int64_t offset_s = 0;
    bool reported = false;
  };

  bool truncated(std::uint64_t at, const std::string& what) {
    issue(IssueKind::kTruncated, at, false,
          "file ends inside " + what + " at byte " + std::to_string(at + in_->available()));
    finish_read_error();
    done_ = true;
    return false;
  }
  bool corrupt(std::uint64_t at, const std::string& what) {
    issue(IssueKind::kCorruptRecord, at, false, what + "; the rest of the file cannot be framed");
    done_ = true;
    return false;
  }
  bool skip(std::uint64_t n) {
    while (n > 0) {
      if (in_->available() == 0 && !in_->refill()) return false;
      const std::size_t k = n < in_->available() ? static_cast<std::size_t>(n) : in_->available();
      in_->consume(k);
      n -= k;
    }
    return true;
  }

  void interface_block(const std::uint8_t* body, std::size_t len, std::uint64_t at) {
    if (len < 8) {
      issue(IssueKind::kMalformed, at, false, "interface block too short");
      return;
    }
    Iface f;
    f.link = rd16(body, big_);
    std::string name = "if" + std::to_string(links_in_section_);
    std::size_t o = 8;
    while (o + 4 <= len) {
      const std::uint16_t code = rd16(body + o, big_), olen = rd16(body + o + 2, big_);
      o += 4;
      if (code == 0 || o + olen > len) break;
      if (code == 2 && olen > 0) name.assign(reinterpret_cast<const char*>(body + o), strnlen(reinterpret_cast<const char*>(body + o), olen));
      if (code == 9 && olen >= 1) {
        f.decimal = (body[o] & 0x80u) == 0;
        f.resol = body[o] & 0x7Fu;
      }
      if (code == 14 && olen >= 8) {
        f.offset_s = static_cast<std::int64_t>(big_ ? (std::uint64_t{rd32(body + o, true)} << 32 | rd32(body + o + 4, true))
                                                    : (std::uint64_t{rd32(body + o + 4, false)} << 32 | rd32(body + o, false)));
        if (f.offset_s > 4000000000LL || f.offset_s < -4000000000LL) f.offset_s = 0;  // not a real offset
      }
      o += (olen + 3u) & ~3u;
    }
    if (names_.size() < 64) {
      ifaces_.push_back(f);
      names_.push_back(name);
    }
    ++links_in_section_;
  }

  bool packet(std::uint32_t if_id, std::uint32_t ts_hi, std::uint32_t ts_lo, std::uint32_t caplen,
              const std::uint8_t* data, std::size_t room, std::uint64_t at, CaptureFrame& out, bool has_time) {
    const std::size_t idx = section_base_ + static_cast<std::size_t>(if_id);
    if (if_id >= links_in_section_ || idx >= ifaces_.size()) {
      issue(IssueKind::kMalformed, at, false, "packet for undeclared interface " + std::to_string(if_id));
      return false;
    }
    Iface& f = ifaces_[idx];
    if (!link_supported(f.link)) {
      if (!f.reported) {
        issue(IssueKind::kUnsupportedLink, at, false,
              "interface " + std::to_string(if_id) + " has link type " + std::to_string(f.link) +
                  ", " + kSupportedLinks + "; its packets are skipped");
        f.reported = true;
      }
      return false;
    }
    if (caplen > room) {
      issue(IssueKind::kMalformed, at, false, "packet longer than its block");
      return false;
    }
    ++record_;
    RecordMeta meta;
    meta.record = record_;
    meta.at = at;
    meta.iface = static_cast<std::uint16_t>(idx);
    meta.file_big = big_;
    if (has_time) {
      const std::uint64_t ts = (std::uint64_t{ts_hi} << 32) | ts_lo;
      std::uint64_t ns;
      if (f.decimal) {
        ns = ts;
        if (f.resol <= 9) {
          for (int i = f.resol; i < 9; ++i) ns *= 10;
        } else {
          for (int i = 9; i < f.resol && i < 40; ++i) ns /= 10;
        }
      } else {
        ns = static_cast<std::uint64_t>(static_cast<long double>(ts) * 1e9L / std::ldexp(1.0L, f.resol));
      }
      // Kept within [0, 8e18] ns so differences of capture times never overflow.
      const std::int64_t t = ns > 4000000000000000000ull ? -1 : static_cast<std::int64_t>(ns) + f.offset_s * 1000000000LL;
      if (t < 0) {
        issue(IssueKind::kMalformed, at, false, "packet " + std::to_string(record_) + ": timestamp out of range");
        return false;
      }
      last_ns_packet_ = t;
    }
    if (f.link == kLinkSocketCan && steady()) return fast_socketcan(data, caplen, big_, last_ns_packet_, record_, at, meta.iface, out);
    meta.time_ns = last_ns_packet_;
    return deliver(f.link, data, caplen, meta, out) == Delivery::kFrame;
  }

  bool big_ = false;
  std::uint64_t block_ = 0, record_ = 0;
  std::uint16_t section_base_ = 0;
  std::uint32_t links_in_section_ = 0;
  std::int64_t last_ns_packet_ = 0;
  std::vector<Iface> ifaces_;
  std::vector<std::string> names_;
  std::string unknown_ = "?";
};

class EmptySource final : public FrameSource {
 public:
  bool next(CaptureFrame&) override { return false; }
  const char* format() const override { return "empty"; }
  const std::string& interface_name(std::uint16_t) const override { return name_; }
  std::uint64_t bytes_read() const override { return 0; }

 private:
  std::string name_ = "?";
};

}  // namespace

std::unique_ptr<FrameSource> open_capture_fd(int fd, bool owns_fd, const std::string& name, std::uint16_t source,
                                             IssueLog& issues, std::size_t buffer, const ReadOptions& options) {
  auto in = std::make_unique<ByteInput>(fd, owns_fd, buffer);
  in->ensure(24);  // fewer bytes is fine: a short text file, or a truncated binary one
  const std::size_t n = in->available();
  const std::uint8_t* h = in->data();
  const std::uint32_t magic = n >= 4 ? rd32(h, false) : 0;
  if (magic == 0xA1B2C3D4u || magic == 0xD4C3B2A1u || magic == 0xA1B23C4Du || magic == 0x4D3CB2A1u) {
    if (n < 24) {
      issues.add(IssueKind::kTruncated, name, n, false, "pcap file ends inside its 24-byte header");
      return std::make_unique<EmptySource>();
    }
    return std::make_unique<PcapSource>(std::move(in), name, source, issues, options.id_order);
  }
  if (magic == 0x0A0D0D0Au) return std::make_unique<PcapngSource>(std::move(in), name, source, issues, options.id_order);
  return std::make_unique<CandumpSource>(std::move(in), name, source, issues, options.relative_times);
}

std::unique_ptr<FrameSource> open_capture(const std::string& path, std::uint16_t source, IssueLog& issues,
                                          const ReadOptions& options) {
  if (path == "-") return open_capture_fd(0, false, "<stdin>", source, issues, ByteInput::kBufferSize, options);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw CaptureOpenError("cannot open " + path + ": " + std::strerror(errno));
  return open_capture_fd(fd, true, path, source, issues, ByteInput::kBufferSize, options);
}

}  // namespace ftskill::capture
