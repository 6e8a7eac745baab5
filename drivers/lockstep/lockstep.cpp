#include "lockstep/lockstep.hpp"

#include "core/hex.hpp"

#include "core/crc.hpp"
#include "slcan/slcan_codec.hpp"

namespace ftskill::lockstep {

namespace {

constexpr char kCr = '\r';
constexpr char kBel = '\a';
// Attempts a whole line gets from a link that takes nothing (SerialPort::write() == 0) before the
// writer gives up. A UART takes a byte every 87 us at 115200 baud; QEMU's USART and a pty take
// everything at once, so this bound only matters for a stuck link.
constexpr std::uint32_t kWriteAttempts = 100000;

// "G" + seq 8 + status 4 + n 1, then n counts of 8.
constexpr std::size_t kSampleHeader = 1 + 8 + 4 + 1;

// A g line's counts: 4 characters of 6 bits each, '0' (0x30) = 0 .. 'o' (0x6F) = 63.
constexpr char kSextetZero = '0';
constexpr std::size_t kShortCountChars = 4;

int sextet_value(char c) {
  const int v = c - kSextetZero;
  return (v >= 0 && v < 64) ? v : -1;
}

}  // namespace

// ---- codec --------------------------------------------------------------------------------------

std::size_t encode_tick(std::uint64_t time_us, char* out, std::size_t cap) {
  constexpr std::size_t n = 1 + 16 + 1;
  if (out == nullptr || cap < n) return 0;
  out[0] = '@';
  write_hex(std::uint64_t{time_us}, 16, out + 1);
  out[17] = kCr;
  return n;
}

std::size_t encode_sample(const RawGaugeSample& sample, char* out, std::size_t cap) {
  if (sample.channels == 0 || sample.channels > RawGaugeSample::kMaxChannels) return 0;
  const std::size_t n = kSampleHeader + 8u * sample.channels + 1;
  if (out == nullptr || cap < n) return 0;
  out[0] = 'G';
  write_hex(std::uint32_t{sample.sequence}, 8, out + 1);
  write_hex(std::uint32_t{sample.device_status}, 4, out + 9);
  out[13] = hex_digit(sample.channels);
  for (std::uint8_t c = 0; c < sample.channels; ++c) {
    write_hex(static_cast<std::uint32_t>(sample.counts[c]), 8, out + kSampleHeader + 8u * c);
  }
  out[n - 1] = kCr;
  return n;
}

std::size_t encode_cell(const char* cell_text, std::size_t len, char* out, std::size_t cap) {
  if (len + 1 > kMaxLine || out == nullptr || cap < len + 2 || (cell_text == nullptr && len != 0)) return 0;
  out[0] = 'K';
  for (std::size_t i = 0; i < len; ++i) out[1 + i] = cell_text[i];
  out[len + 1] = kCr;
  return len + 2;
}

std::size_t encode_end(char* out, std::size_t cap) {
  if (out == nullptr || cap < 2) return 0;
  out[0] = 'X';
  out[1] = kCr;
  return 2;
}

std::size_t encode_error(LockstepError e, char* out, std::size_t cap) {
  if (out == nullptr || cap < 4) return 0;
  out[0] = 'E';
  write_hex(std::uint32_t{static_cast<std::uint8_t>(e)}, 2, out + 1);
  out[3] = kCr;
  return 4;
}

std::size_t encode_short_sample(const RawGaugeSample& sample, std::uint32_t previous_sequence, char* out,
                                std::size_t cap) {
  if (out == nullptr || cap < kShortSampleLine) return 0;
  if (sample.channels != kShortSampleChannels || sample.device_status != 0) return 0;
  if (sample.sequence != static_cast<std::uint32_t>(previous_sequence + 1u)) return 0;
  for (std::size_t c = 0; c < kShortSampleChannels; ++c) {
    if (sample.counts[c] < kShortCountMin || sample.counts[c] > kShortCountMax) return 0;
  }
  out[0] = 'g';
  for (std::size_t c = 0; c < kShortSampleChannels; ++c) {
    std::uint32_t v = static_cast<std::uint32_t>(sample.counts[c]) & 0xFFFFFFu;  // 24-bit two's complement
    char* digits = out + 1 + kShortCountChars * c;
    for (std::size_t i = 0; i < kShortCountChars; ++i) {
      digits[kShortCountChars - 1 - i] = static_cast<char>(kSextetZero + (v & 0x3Fu));
      v >>= 6;
    }
  }
  out[kShortSampleLine - 1] = kCr;
  return kShortSampleLine;
}

std::size_t encode_next_tick(char* out, std::size_t cap) {
  if (out == nullptr || cap < 2) return 0;
  out[0] = '+';
  out[1] = kCr;
  return 2;
}

bool decode_short_sample(const char* line, std::size_t len, std::uint32_t previous_sequence, RawGaugeSample& sample) {
  if (line == nullptr || len != kShortSampleLine - 1 || line[0] != 'g') return false;
  RawGaugeSample s;
  for (std::size_t c = 0; c < kShortSampleChannels; ++c) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < kShortCountChars; ++i) {
      const int d = sextet_value(line[1 + kShortCountChars * c + i]);
      if (d < 0) return false;
      v = (v << 6) | static_cast<std::uint32_t>(d);
    }
    // Sign-extend the 24-bit value.
    s.counts[c] = (v & 0x800000u) != 0 ? static_cast<std::int32_t>(v) - (1 << 24) : static_cast<std::int32_t>(v);
  }
  s.channels = static_cast<std::uint8_t>(kShortSampleChannels);
  s.sequence = static_cast<std::uint32_t>(previous_sequence + 1u);
  s.device_status = 0;
  s.timestamp_us = 0;
  sample = s;
  return true;
}

bool decode_next_tick(const char* line, std::size_t len) { return line != nullptr && len == 1 && line[0] == '+'; }

std::size_t encode_flash_header(std::uint32_t offset, std::uint32_t length, std::uint32_t crc, char* out,
                                std::size_t cap) {
  if (out == nullptr || cap < kFlashHeaderLine) return 0;
  out[0] = 'F';
  write_hex(std::uint32_t{offset}, 8, out + 1);
  write_hex(std::uint32_t{length}, 8, out + 9);
  write_hex(std::uint32_t{crc}, 8, out + 17);
  out[kFlashHeaderLine - 1] = kCr;
  return kFlashHeaderLine;
}

std::size_t encode_flash_chunk(const std::uint8_t* data, std::size_t len, char* out, std::size_t cap) {
  const std::size_t n = 1 + 2 * len + 1;
  if (data == nullptr || len == 0 || len > kFlashChunkBytes || out == nullptr || cap < n) return 0;
  out[0] = 'f';
  for (std::size_t i = 0; i < len; ++i) write_hex(std::uint32_t{data[i]}, 2, out + 1 + 2 * i);
  out[n - 1] = kCr;
  return n;
}

bool decode_flash_header(const char* line, std::size_t len, std::uint32_t& offset, std::uint32_t& length,
                         std::uint32_t& crc) {
  if (line == nullptr || len != kFlashHeaderLine - 1 || line[0] != 'F') return false;
  std::uint64_t o = 0, l = 0, c = 0;
  if (!read_hex(line + 1, 8, o) || !read_hex(line + 9, 8, l) || !read_hex(line + 17, 8, c)) return false;
  offset = static_cast<std::uint32_t>(o);
  length = static_cast<std::uint32_t>(l);
  crc = static_cast<std::uint32_t>(c);
  return true;
}

bool decode_flash_chunk(const char* line, std::size_t len, std::uint8_t* out, std::size_t& len_out) {
  if (line == nullptr || out == nullptr || len < 3 || line[0] != 'f' || (len - 1) % 2 != 0) return false;
  const std::size_t n = (len - 1) / 2;
  if (n > kFlashChunkBytes) return false;
  std::uint8_t bytes[kFlashChunkBytes];
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t v = 0;
    if (!read_hex(line + 1 + 2 * i, 2, v)) return false;
    bytes[i] = static_cast<std::uint8_t>(v);
  }
  for (std::size_t i = 0; i < n; ++i) out[i] = bytes[i];
  len_out = n;
  return true;
}

bool decode_tick(const char* line, std::size_t len, std::uint64_t& time_us) {
  if (line == nullptr || len != 17 || line[0] != '@') return false;
  std::uint64_t t = 0;
  if (!read_hex(line + 1, 16, t)) return false;
  time_us = t;
  return true;
}

bool decode_sample(const char* line, std::size_t len, RawGaugeSample& sample) {
  if (line == nullptr || len < kSampleHeader + 8 || line[0] != 'G') return false;
  const int n = hex_value(line[13]);
  if (n < 1 || n > RawGaugeSample::kMaxChannels) return false;
  if (len != kSampleHeader + 8u * static_cast<std::size_t>(n)) return false;
  std::uint64_t seq = 0, status = 0;
  if (!read_hex(line + 1, 8, seq) || !read_hex(line + 9, 4, status)) return false;
  RawGaugeSample s;
  for (int c = 0; c < n; ++c) {
    std::uint64_t v = 0;
    if (!read_hex(line + kSampleHeader + 8u * static_cast<std::size_t>(c), 8, v)) return false;
    s.counts[c] = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));  // two's complement
  }
  s.channels = static_cast<std::uint8_t>(n);
  s.sequence = static_cast<std::uint32_t>(seq);
  s.device_status = static_cast<std::uint16_t>(status);
  s.timestamp_us = 0;
  sample = s;
  return true;
}

// ---- front end and CAN port ---------------------------------------------------------------------

bool LockstepFrontEnd::data_ready() const { return size_ != 0; }

Status LockstepFrontEnd::read(RawGaugeSample& out) {
  if (size_ == 0) return Status::kEmpty;
  out = queue_[head_];
  head_ = (head_ + 1) % kSampleQueue;
  --size_;
  return Status::kOk;
}

std::size_t LockstepCanPort::write(const std::uint8_t* data, std::size_t len) {
  return link_->write_line(reinterpret_cast<const char*>(data), len);
}

std::size_t LockstepCanPort::read(std::uint8_t* out, std::size_t max) {
  std::size_t n = 0;
  while (n < max && size_ > 0) {
    out[n++] = bytes_[head_++];
    --size_;
  }
  if (size_ == 0) head_ = 0;
  return n;
}

// ---- link ---------------------------------------------------------------------------------------

LockstepLink::LockstepLink(SerialPort& link, Storage* flash) : link_(link), flash_(flash) { can_port_.link_ = this; }

std::size_t LockstepLink::write_line(const char* line, std::size_t len) {
  std::size_t done = 0;
  for (std::uint32_t attempt = 0; done < len && attempt < kWriteAttempts; ++attempt) {
    done += link_.write(reinterpret_cast<const std::uint8_t*>(line) + done, len - done);
  }
  return done;
}

void LockstepLink::refuse(LockstepError e) {
  ++counters_.errors;
  switch (e) {
    case LockstepError::kMalformed: ++counters_.malformed; break;
    case LockstepError::kOverlong: ++counters_.overlong; break;
    case LockstepError::kClockBackwards: ++counters_.clock_backwards; break;
    case LockstepError::kFramesFull: ++counters_.frames_full; break;
    case LockstepError::kSamplesFull: ++counters_.samples_full; break;
    case LockstepError::kCellTooLate: break;
    case LockstepError::kFlashTooLate:
    case LockstepError::kFlashRange:
    case LockstepError::kFlashCheck: ++counters_.flash_refused; break;
  }
  char line[4];
  const std::size_t n = encode_error(e, line, sizeof line);
  (void)write_line(line, n);
}

Status LockstepLink::answer_tick() {
  char line[18];
  const std::size_t n = encode_tick(clock_.now_us(), line, sizeof line);
  return write_line(line, n) == n ? Status::kOk : Status::kFull;
}

Status LockstepLink::answer_end() {
  char line[2];
  const std::size_t n = encode_end(line, sizeof line);
  return write_line(line, n) == n ? Status::kOk : Status::kFull;
}

LockstepLink::Event LockstepLink::poll() {
  for (std::size_t i = 0; i < kMaxBytesPerPoll; ++i) {
    std::uint8_t b = 0;
    if (link_.read(&b, 1) == 0) break;
    const char c = static_cast<char>(b);
    if (c != kCr && c != kBel) {
      if (c == '\n' && line_len_ == 0 && !discarding_) continue;  // tolerate CR LF
      if (discarding_) continue;
      if (line_len_ == kMaxLine) {
        discarding_ = true;
        continue;
      }
      line_[line_len_++] = c;
      continue;
    }
    const std::size_t len = line_len_;
    line_len_ = 0;
    if (discarding_) {
      discarding_ = false;
      refuse(LockstepError::kOverlong);
      continue;
    }
    const Event e = handle_line(len, c == kBel);
    if (e != Event::kNone) return e;
  }
  return Event::kNone;
}

LockstepLink::Event LockstepLink::handle_line(std::size_t len, bool bel) {
  const char* line = line_;
  if (bel) {
    // An adapter's error reply is a lone BEL; BEL after other characters is not a record.
    if (len != 0) {
      refuse(LockstepError::kMalformed);
      return Event::kNone;
    }
    const char reply[] = {kBel};
    hold_frame_line(reply, 1);
    return Event::kNone;
  }
  if (len == 0) {
    const char reply[] = {kCr};
    hold_frame_line(reply, 1);
    return Event::kNone;
  }
  switch (line[0]) {
    case 't':
    case 'T':
    case 'r':
    case 'R': {
      CanFrame f;
      if (len > slcan::kMaxLine || slcan::parse_frame(line, len, f) != slcan::ParseResult::kOk) {
        refuse(LockstepError::kMalformed);
        return Event::kNone;
      }
      line_[len] = kCr;  // line_ has room: len <= slcan::kMaxLine < kMaxLine
      hold_frame_line(line, len + 1);
      return Event::kNone;
    }
    case 'z':
    case 'Z': {
      if (len != 1) {
        refuse(LockstepError::kMalformed);
        return Event::kNone;
      }
      const char reply[] = {line[0], kCr};
      hold_frame_line(reply, 2);
      return Event::kNone;
    }
    case 'G': {
      RawGaugeSample s;
      if (!decode_sample(line, len, s)) {
        refuse(LockstepError::kMalformed);
      } else {
        hold_sample(s);
      }
      return Event::kNone;
    }
    case 'g': {
      RawGaugeSample s;
      if (!sampled_ || !decode_short_sample(line, len, last_sequence_, s)) {
        refuse(LockstepError::kMalformed);
      } else {
        hold_sample(s);
      }
      return Event::kNone;
    }
    case '+': {
      if (!decode_next_tick(line, len) || !ticked_ || clock_.now_us_ > ~std::uint64_t{0} - kTickStepUs) {
        refuse(LockstepError::kMalformed);
        return Event::kNone;
      }
      close_flash();
      tick(clock_.now_us_ + kTickStepUs);
      return Event::kTick;
    }
    case '@': {
      std::uint64_t t = 0;
      if (!decode_tick(line, len, t)) {
        refuse(LockstepError::kMalformed);
        return Event::kNone;
      }
      if (t < clock_.now_us_) {
        refuse(LockstepError::kClockBackwards);
        return Event::kNone;
      }
      close_flash();
      tick(t);
      return Event::kTick;
    }
    case 'K': {
      if (ticked_) {
        refuse(LockstepError::kCellTooLate);
        return Event::kNone;
      }
      close_flash();
      cell_len_ = len - 1;
      for (std::size_t i = 0; i < cell_len_; ++i) cell_[i] = line[1 + i];
      return Event::kCell;
    }
    case 'X':
      if (len != 1) {
        refuse(LockstepError::kMalformed);
        return Event::kNone;
      }
      close_flash();
      return Event::kEnd;
    case 'F':
      open_flash(line, len);
      return Event::kNone;
    case 'f':
      program_flash(line, len);
      return Event::kNone;
    default:
      refuse(LockstepError::kMalformed);
      return Event::kNone;
  }
}

void LockstepLink::open_flash(const char* line, std::size_t len) {
  std::uint32_t offset = 0, length = 0, crc = 0;
  if (!decode_flash_header(line, len, offset, length, crc)) {
    abort_flash(LockstepError::kMalformed);
    return;
  }
  if (flash_ == nullptr || flash_closed_) {
    refuse(LockstepError::kFlashTooLate);
    return;
  }
  const std::size_t unit = flash_->program_unit();
  if (flash_open_ || length == 0 || unit == 0 || offset % unit != 0 || length % unit != 0 ||
      offset > flash_->size() || length > flash_->size() - offset) {
    abort_flash(LockstepError::kFlashRange);  // also ends a transfer that was open
    return;
  }
  flash_open_ = true;
  flash_offset_ = offset;
  flash_length_ = length;
  flash_crc_ = crc;
  flash_done_ = 0;
}

void LockstepLink::program_flash(const char* line, std::size_t len) {
  if (flash_ == nullptr || flash_closed_) {
    refuse(LockstepError::kFlashTooLate);
    return;
  }
  std::uint8_t chunk[kFlashChunkBytes];
  std::size_t n = 0;
  if (!decode_flash_chunk(line, len, chunk, n)) {
    abort_flash(LockstepError::kMalformed);
    return;
  }
  if (!flash_open_ || n > flash_length_ - flash_done_ || n % flash_->program_unit() != 0) {
    abort_flash(LockstepError::kFlashRange);
    return;
  }
  if (!ok(flash_->program(flash_offset_ + flash_done_, chunk, n))) {
    abort_flash(LockstepError::kFlashCheck);
    return;
  }
  flash_done_ += static_cast<std::uint32_t>(n);
  if (flash_done_ < flash_length_) return;

  // The whole transfer is in: read it back (what NOR programming left) and check its CRC.
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint32_t at = 0; at < flash_length_;) {
    const std::size_t piece = flash_length_ - at < kFlashChunkBytes ? flash_length_ - at : kFlashChunkBytes;
    if (!ok(flash_->read(flash_offset_ + at, chunk, piece))) {
      abort_flash(LockstepError::kFlashCheck);
      return;
    }
    crc = crc32_update(crc, chunk, piece);
    at += static_cast<std::uint32_t>(piece);
  }
  if ((crc ^ 0xFFFFFFFFu) != flash_crc_) {
    abort_flash(LockstepError::kFlashCheck);
    return;
  }
  flash_open_ = false;
  ++counters_.flash_transfers;
  counters_.flash_bytes += flash_length_;
  char answer[kFlashHeaderLine];
  const std::size_t a = encode_flash_header(flash_offset_, flash_length_, flash_crc_, answer, sizeof answer);
  (void)write_line(answer, a);
}

void LockstepLink::abort_flash(LockstepError e) {
  refuse(e);
  if (!flash_open_) return;
  flash_open_ = false;
  const std::size_t block = flash_->block_size();
  if (block == 0) return;
  const std::size_t last = (flash_offset_ + flash_length_ - 1) / block;  // length > 0 while open
  for (std::size_t b = flash_offset_ / block; b <= last; ++b) (void)flash_->erase(b);
}

void LockstepLink::close_flash() {
  if (flash_open_) abort_flash(LockstepError::kFlashCheck);
  flash_closed_ = true;
}

void LockstepLink::hold_frame_line(const char* bytes, std::size_t n) {
  if (can_port_.size_ + pending_bytes_size_ + n > kFrameBytes) {
    refuse(LockstepError::kFramesFull);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) pending_bytes_[pending_bytes_size_++] = static_cast<std::uint8_t>(bytes[i]);
  ++counters_.frame_lines;
}

void LockstepLink::hold_sample(const RawGaugeSample& s) {
  if (front_end_.size_ + pending_samples_size_ >= kSampleQueue) {
    refuse(LockstepError::kSamplesFull);
    return;
  }
  pending_samples_[pending_samples_size_++] = s;
  ++counters_.samples;
  sampled_ = true;
  last_sequence_ = s.sequence;
}

void LockstepLink::tick(std::uint64_t time_us) {
  // The clock first: whatever reads the new input from here on sees the tick's time.
  clock_.now_us_ = time_us;
  ticked_ = true;
  ++counters_.ticks;

  // Samples: appended behind those the front end has not read yet (room was checked on arrival).
  for (std::size_t i = 0; i < pending_samples_size_; ++i) {
    RawGaugeSample s = pending_samples_[i];
    s.timestamp_us = time_us;
    front_end_.queue_[(front_end_.head_ + front_end_.size_) % kSampleQueue] = s;
    ++front_end_.size_;
  }
  pending_samples_size_ = 0;

  // Frame bytes: the unread rest moves to the front, the new lines follow.
  LockstepCanPort& p = can_port_;
  if (p.head_ != 0) {
    for (std::size_t i = 0; i < p.size_; ++i) p.bytes_[i] = p.bytes_[p.head_ + i];
    p.head_ = 0;
  }
  for (std::size_t i = 0; i < pending_bytes_size_; ++i) p.bytes_[p.size_ + i] = pending_bytes_[i];
  p.size_ += pending_bytes_size_;
  pending_bytes_size_ = 0;
}

}  // namespace ftskill::lockstep
