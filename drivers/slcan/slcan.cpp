#include "slcan/slcan.hpp"

#include "core/hex.hpp"

namespace ftskill::slcan {

// ---- SerialTx -----------------------------------------------------------------------------------

bool SerialTx::put(const char* bytes, std::size_t n) {
  flush();
  if (n > kCapacity - size_) return false;
  for (std::size_t i = 0; i < n; ++i) ring_[(head_ + size_ + i) % kCapacity] = static_cast<std::uint8_t>(bytes[i]);
  size_ += n;
  flush();
  return true;
}

void SerialTx::flush() {
  while (size_ > 0) {
    // The contiguous run from head_ to the end of the ring or of the data.
    const std::size_t run = (head_ + size_ <= kCapacity) ? size_ : kCapacity - head_;
    const std::size_t written = port_.write(ring_ + head_, run);
    if (written == 0) return;
    head_ = (head_ + written) % kCapacity;
    size_ -= written;
  }
  head_ = 0;
}

// ---- SlcanBus -----------------------------------------------------------------------------------

Status SlcanBus::open(std::uint32_t bitrate) {
  const int code = bitrate_code(bitrate);
  if (code < 0) return Status::kInvalidArgument;
  const char lines[] = {'C', kCr, 'S', static_cast<char>('0' + code), kCr, 'O', kCr};
  if (!tx_.put(lines, sizeof lines)) return Status::kFull;
  open_ = true;
  return Status::kOk;
}

Status SlcanBus::close() {
  const char line[] = {'C', kCr};
  if (!tx_.put(line, sizeof line)) return Status::kFull;
  open_ = false;
  return Status::kOk;
}

Status SlcanBus::request_status() {
  const char line[] = {'F', kCr};
  return tx_.put(line, sizeof line) ? Status::kOk : Status::kFull;
}

CanSendResult SlcanBus::send(const CanFrame& frame) {
  service();
  char line[kMaxLine + 1];
  const std::size_t n = open_ ? format_frame(frame, line, sizeof line) : 0;
  if (n == 0) {
    ++counters_.tx_dropped;
    return CanSendResult::kError;
  }
  if (!tx_.put(line, n)) {
    ++counters_.tx_dropped;
    return CanSendResult::kQueueFull;
  }
  ++counters_.tx_frames;
  return CanSendResult::kSent;
}

bool SlcanBus::receive(CanRxFrame& out) {
  service();
  if (!rx_.pop(out)) return false;
  ++counters_.rx_frames;
  return true;
}

void SlcanBus::service() {
  tx_.flush();
  std::uint8_t buf[64];
  std::size_t total = 0;
  while (total < kMaxBytesPerService) {
    const std::size_t n = port_.read(buf, sizeof buf);
    if (n == 0) break;
    total += n;
    for (std::size_t i = 0; i < n; ++i) {
      if (lines_.feed(static_cast<char>(buf[i]))) handle_line();
    }
  }
}

void SlcanBus::handle_line() {
  if (lines_.error_reply()) {
    ++slcan_counters_.error_replies;
    return;
  }
  const char* line = lines_.line();
  const std::size_t len = lines_.length();
  if (len == 0) {
    ++slcan_counters_.ok_replies;
    return;
  }
  if (len == 1 && (line[0] == 'z' || line[0] == 'Z')) {
    ++slcan_counters_.tx_acks;
    return;
  }
  if (line[0] == 'F' && len == 3) {
    const int hi = line[1] <= '9' ? line[1] - '0' : (line[1] | 0x20) - 'a' + 10;
    const int lo = line[2] <= '9' ? line[2] - '0' : (line[2] | 0x20) - 'a' + 10;
    const std::uint32_t flags = static_cast<std::uint32_t>(((hi & 0xF) << 4) | (lo & 0xF));
    slcan_counters_.status_flags |= flags;
    if (flags & 0x80u) ++counters_.bus_errors;
    return;
  }
  CanFrame f;
  const ParseResult r = parse_frame(line, len, f);
  if (r == ParseResult::kNotAFrame) {
    ++slcan_counters_.other_lines;
    return;
  }
  if (r != ParseResult::kOk) {
    ++counters_.rx_malformed;
    return;
  }
  if (!rx_.push(CanRxFrame{f, clock_.now_us()})) ++counters_.rx_overruns;
}

// ---- SlcanAdapter -------------------------------------------------------------------------------

void SlcanAdapter::reply(const char* text, std::size_t n) {
  if (!tx_.put(text, n)) flags_ |= 0x02u;  // our serial ring is full: report as "TX FIFO full"
}

void SlcanAdapter::poll() {
  tx_.flush();
  std::uint8_t buf[64];
  std::size_t total = 0;
  while (total < kMaxBytesPerPoll) {
    const std::size_t n = port_.read(buf, sizeof buf);
    if (n == 0) break;
    total += n;
    for (std::size_t i = 0; i < n; ++i) {
      if (lines_.feed(static_cast<char>(buf[i])) && !lines_.error_reply()) handle_command(lines_.line(), lines_.length());
    }
  }
  CanRxFrame rx;
  for (std::size_t i = 0; i < kMaxFramesPerPoll && bus_.receive(rx); ++i) {
    if (!open_) continue;  // a closed channel receives nothing
    char line[kMaxLine + 1];
    const std::int32_t ts = timestamps_ ? static_cast<std::int32_t>((rx.timestamp_us / 1000u) % 60000u) : -1;
    const std::size_t n = format_frame(rx.frame, line, sizeof line, ts);
    if (n == 0) continue;
    if (tx_.put(line, n)) {
      ++frames_out_;
    } else {
      flags_ |= 0x02u;
    }
  }
  if (bus_.bus_off()) flags_ |= 0x80u;
}

void SlcanAdapter::handle_command(const char* line, std::size_t len) {
  static constexpr char kOk[] = {kCr};
  static constexpr char kErr[] = {kBel};
  ++commands_;
  if (len == 0) {  // an empty line: python-can and others send CRs to flush a half line
    reply(kOk, 1);
    return;
  }
  bool good = false;
  switch (line[0]) {
    case 'S':
      if (len == 2 && !open_ && line[1] >= '0' && line[1] <= '8') {
        bitrate_ = kBitrates[line[1] - '0'];
        good = true;
      }
      break;
    case 'O':
      if (len == 1 && !open_) open_ = good = true;
      break;
    case 'C':  // closing a closed channel is accepted: hosts send C first to reset the adapter
      if (len == 1) {
        open_ = false;
        good = true;
      }
      break;
    case 'V':
      if (len == 1) {
        reply("V1013\r", 6);
        return;
      }
      break;
    case 'N':
      if (len == 1) {
        reply("NFT01\r", 6);
        return;
      }
      break;
    case 'F':
      if (len == 1) {
        const char text[] = {'F', hex_digit(static_cast<std::uint32_t>(flags_) >> 4), hex_digit(flags_), kCr};
        flags_ = 0;
        reply(text, sizeof text);
        return;
      }
      break;
    case 'Z':
      if (len == 2 && (line[1] == '0' || line[1] == '1')) {
        timestamps_ = line[1] == '1';
        good = true;
      }
      break;
    case 't':
    case 'T':
    case 'r':
    case 'R': {
      CanFrame f;
      if (!open_ || parse_frame(line, len, f) != ParseResult::kOk) break;
      const CanSendResult r = bus_.send(f);
      if (r != CanSendResult::kSent) {
        if (r == CanSendResult::kQueueFull) flags_ |= 0x02u;
        break;
      }
      ++frames_in_;
      const char ack[] = {f.extended ? 'Z' : 'z', kCr};
      reply(ack, sizeof ack);
      return;
    }
    default: break;
  }
  if (good) {
    reply(kOk, 1);
  } else {
    ++refused_;
    reply(kErr, 1);
  }
}

}  // namespace ftskill::slcan
