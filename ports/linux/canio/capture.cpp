#include "canio/capture.hpp"

#include <cstring>
#include <stdexcept>

#include "core/bytes.hpp"
#include "core/hex.hpp"

namespace ftskill::canio {
namespace {

// pcap's headers are little-endian (we write the 0xA1B2C3D4 magic that way); the SocketCAN
// header's identifier inside a record is big-endian, the one big-endian field we write.
void put_be32(std::ofstream& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                     static_cast<char>(v)};
  out.write(b, 4);
}
void write_le32(std::ofstream& out, std::uint32_t v) {
  std::uint8_t b[4];
  put_le32(b, v);
  out.write(reinterpret_cast<const char*>(b), 4);
}
void write_le16(std::ofstream& out, std::uint16_t v) {
  std::uint8_t b[2];
  put_le16(b, v);
  out.write(reinterpret_cast<const char*>(b), 2);
}
bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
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
  for (int i = id_digits - 1; i >= 0; --i) out[n++] = hex_digit(frame.id >> (4 * i));
  out[n++] = '#';
  if (frame.remote) {
    out[n++] = 'R';
    if (frame.dlc != 0) out[n++] = hex_digit(frame.dlc);
  } else {
    for (std::uint8_t i = 0; i < frame.dlc && i < 8; ++i) {
      out[n++] = hex_digit(static_cast<std::uint32_t>(frame.data[i]) >> 4);
      out[n++] = hex_digit(frame.data[i]);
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
  write_le32(out_, 0xA1B2C3D4u);  // microsecond timestamps, written little-endian
  write_le16(out_, 2);
  write_le16(out_, 4);
  write_le32(out_, 0);      // thiszone
  write_le32(out_, 0);      // sigfigs
  write_le32(out_, 65535);  // snaplen
  write_le32(out_, kLinkTypeCanSocketCan);
}

void PcapWriter::write(const CanFrame& frame, std::uint64_t timestamp_us) {
  write_le32(out_, static_cast<std::uint32_t>(timestamp_us / 1000000u));
  write_le32(out_, static_cast<std::uint32_t>(timestamp_us % 1000000u));
  write_le32(out_, 16);
  write_le32(out_, 16);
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

}  // namespace ftskill::canio
