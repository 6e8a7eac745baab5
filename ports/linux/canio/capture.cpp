#include "canio/capture.hpp"

#include <cstring>
#include <stdexcept>

namespace ftskill::canio {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

void put_be32(std::ofstream& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                     static_cast<char>(v)};
  out.write(b, 4);
}
void put_le32(std::ofstream& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16),
                     static_cast<char>(v >> 24)};
  out.write(b, 4);
}
void put_le16(std::ofstream& out, std::uint16_t v) {
  const char b[2] = {static_cast<char>(v), static_cast<char>(v >> 8)};
  out.write(b, 2);
}
bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

std::size_t format_candump_line(const CanFrame& frame, std::uint64_t timestamp_us, const char* interface, char* out) {
  std::size_t n = 0;
  out[n++] = '(';
  // seconds, then exactly six digits of microseconds
  char digits[24];
  std::size_t d = 0;
  std::uint64_t s = timestamp_us / 1000000u;
  do {
    digits[d++] = static_cast<char>('0' + s % 10);
    s /= 10;
  } while (s != 0);
  while (d > 0) out[n++] = digits[--d];
  out[n++] = '.';
  std::uint32_t us = static_cast<std::uint32_t>(timestamp_us % 1000000u);
  for (int i = 5; i >= 0; --i) {
    out[n + static_cast<std::size_t>(i)] = static_cast<char>('0' + us % 10);
    us /= 10;
  }
  n += 6;
  out[n++] = ')';
  out[n++] = ' ';
  for (const char* p = interface; *p != '\0' && n < 40; ++p) out[n++] = *p;
  out[n++] = ' ';
  const int id_digits = frame.extended ? 8 : 3;
  for (int i = id_digits - 1; i >= 0; --i) out[n++] = kHex[(frame.id >> (4 * i)) & 0xFu];
  out[n++] = '#';
  if (frame.remote) {
    out[n++] = 'R';
    if (frame.dlc != 0) out[n++] = kHex[frame.dlc & 0xFu];
  } else {
    for (std::uint8_t i = 0; i < frame.dlc && i < 8; ++i) {
      out[n++] = kHex[frame.data[i] >> 4];
      out[n++] = kHex[frame.data[i] & 0xFu];
    }
  }
  out[n] = '\0';
  return n;
}

CandumpLogWriter::CandumpLogWriter(const std::string& path, std::string interface)
    : out_(path, std::ios::binary | std::ios::trunc), path_(path), interface_(std::move(interface)) {
  if (!out_) throw std::runtime_error("--capture: cannot write " + path);
  if (interface_.empty() || interface_.size() > 15) throw std::invalid_argument("capture interface name must be 1..15 characters");
}

void CandumpLogWriter::write(const CanFrame& frame, std::uint64_t timestamp_us) {
  char line[64];
  const std::size_t n = format_candump_line(frame, timestamp_us, interface_.c_str(), line);
  line[n] = '\n';
  out_.write(line, static_cast<std::streamsize>(n + 1));
  if (!out_) throw std::runtime_error("--capture: write to " + path_ + " failed");
  ++frames_;
}

void CandumpLogWriter::flush() { out_.flush(); }

PcapWriter::PcapWriter(const std::string& path) : out_(path, std::ios::binary | std::ios::trunc), path_(path) {
  if (!out_) throw std::runtime_error("--capture: cannot write " + path);
  put_le32(out_, 0xA1B2C3D4u);  // microsecond timestamps, written little-endian
  put_le16(out_, 2);
  put_le16(out_, 4);
  put_le32(out_, 0);      // thiszone
  put_le32(out_, 0);      // sigfigs
  put_le32(out_, 65535);  // snaplen
  put_le32(out_, kLinkTypeCanSocketCan);
}

void PcapWriter::write(const CanFrame& frame, std::uint64_t timestamp_us) {
  put_le32(out_, static_cast<std::uint32_t>(timestamp_us / 1000000u));
  put_le32(out_, static_cast<std::uint32_t>(timestamp_us % 1000000u));
  put_le32(out_, 16);
  put_le32(out_, 16);
  std::uint32_t id = frame.id;
  if (frame.extended) id |= 0x80000000u;
  if (frame.remote) id |= 0x40000000u;
  put_be32(out_, id);
  const char header[4] = {static_cast<char>(frame.dlc), 0, 0, 0};
  out_.write(header, 4);
  char data[8] = {};
  if (!frame.remote) std::memcpy(data, frame.data, frame.dlc);
  out_.write(data, 8);
  if (!out_) throw std::runtime_error("--capture: write to " + path_ + " failed");
  ++frames_;
}

void PcapWriter::flush() { out_.flush(); }

std::unique_ptr<CaptureWriter> open_capture(const std::string& path, const std::string& interface) {
  if (ends_with(path, ".log")) return std::make_unique<CandumpLogWriter>(path, interface);
  if (ends_with(path, ".pcap")) return std::make_unique<PcapWriter>(path);
  throw std::invalid_argument("--capture: '" + path + "' must end in .log (candump log) or .pcap (LINKTYPE_CAN_SOCKETCAN)");
}

CanSendResult CapturingCanBus::send(const CanFrame& frame) {
  const CanSendResult r = inner_.send(frame);
  if (r == CanSendResult::kSent) capture_.write(frame, epoch_us_ + clock_.now_us());
  return r;
}

bool CapturingCanBus::receive(CanRxFrame& out) {
  if (!inner_.receive(out)) return false;
  capture_.write(out.frame, epoch_us_ + out.timestamp_us);
  return true;
}

CandumpRecord parse_candump_line(const std::string& line) {
  auto fail = [](std::size_t column, const std::string& what) {
    throw std::invalid_argument("column " + std::to_string(column + 1) + ": " + what);
  };
  CandumpRecord r;
  std::size_t i = 0;
  if (line.empty() || line[0] != '(') fail(0, "expected '(' and a timestamp");
  ++i;
  std::uint64_t sec = 0;
  const std::size_t sec_start = i;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') sec = sec * 10 + static_cast<std::uint64_t>(line[i++] - '0');
  if (i == sec_start || i >= line.size() || line[i] != '.') fail(i, "expected seconds and '.'");
  ++i;
  std::uint64_t us = 0;
  for (int k = 0; k < 6; ++k, ++i) {
    if (i >= line.size() || line[i] < '0' || line[i] > '9') fail(i, "expected six digits of microseconds");
    us = us * 10 + static_cast<std::uint64_t>(line[i] - '0');
  }
  if (i >= line.size() || line[i] != ')') fail(i, "expected ')'");
  ++i;
  if (i >= line.size() || line[i] != ' ') fail(i, "expected a space before the interface");
  ++i;
  const std::size_t if_start = i;
  while (i < line.size() && line[i] != ' ') ++i;
  if (i == if_start || i >= line.size()) fail(i, "expected an interface name and a space");
  r.interface = line.substr(if_start, i - if_start);
  ++i;
  const std::size_t id_start = i;
  std::uint32_t id = 0;
  while (i < line.size() && line[i] != '#') {
    const int h = hex_value(line[i]);
    if (h < 0) fail(i, "expected a hex identifier");
    id = (id << 4) | static_cast<std::uint32_t>(h);
    ++i;
  }
  const std::size_t id_len = i - id_start;
  if (i >= line.size() || (id_len != 3 && id_len != 8)) fail(i, "expected 3 or 8 hex digits of identifier, then '#'");
  r.frame.extended = id_len == 8;
  r.frame.id = id;
  if (!r.frame.valid()) fail(id_start, "identifier out of range");
  ++i;
  if (i < line.size() && line[i] == 'R') {
    r.frame.remote = true;
    ++i;
    if (i < line.size()) {
      const int h = hex_value(line[i]);
      if (h < 0 || h > 8) fail(i, "expected a DLC digit 0..8 after R");
      r.frame.dlc = static_cast<std::uint8_t>(h);
      ++i;
    }
  } else {
    while (i + 1 < line.size() + 1 && i < line.size()) {
      if (r.frame.dlc == 8) fail(i, "more than 8 data bytes");
      const int hi = hex_value(line[i]);
      const int lo = i + 1 < line.size() ? hex_value(line[i + 1]) : -1;
      if (hi < 0 || lo < 0) fail(i, "expected two hex digits per data byte");
      r.frame.data[r.frame.dlc++] = static_cast<std::uint8_t>((hi << 4) | lo);
      i += 2;
    }
  }
  if (i != line.size()) fail(i, "unexpected characters at the end");
  r.timestamp_us = sec * 1000000u + us;
  return r;
}

}  // namespace ftskill::canio
