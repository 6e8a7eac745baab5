// ports/linux/sim/capture_writer.cpp — see capture_writer.hpp.
#include "sim/capture_writer.hpp"

#include <stdexcept>

namespace ftskill::sim {
namespace {

void put32le(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put16le(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

}  // namespace

CaptureWriter::CaptureWriter(const std::string& path, const std::string& interface) : interface_(interface) {
  pcap_ = path.size() >= 5 && path.compare(path.size() - 5, 5, ".pcap") == 0;
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw std::runtime_error("cannot write " + path);
  if (pcap_) {
    std::uint8_t h[24];
    put32le(h, 0xA1B2C3D4u);  // microsecond timestamps
    put16le(h + 4, 2);
    put16le(h + 6, 4);
    put32le(h + 8, 0);
    put32le(h + 12, 0);
    put32le(h + 16, 65535);
    put32le(h + 20, 227);  // LINKTYPE_CAN_SOCKETCAN
    std::fwrite(h, 1, sizeof h, file_);
  }
}

CaptureWriter::~CaptureWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CaptureWriter::write(const CanFrame& f, std::uint64_t t_us) {
  ++frames_;
  const std::uint64_t sec = kEpochSeconds + t_us / 1000000, usec = t_us % 1000000;
  if (pcap_) {
    std::uint8_t rec[16 + 16] = {};
    put32le(rec, static_cast<std::uint32_t>(sec));
    put32le(rec + 4, static_cast<std::uint32_t>(usec));
    put32le(rec + 8, 16);
    put32le(rec + 12, 16);
    std::uint32_t id = f.id | (f.extended ? 0x80000000u : 0u) | (f.remote ? 0x40000000u : 0u);
    std::uint8_t* c = rec + 16;
    c[0] = static_cast<std::uint8_t>(id >> 24);  // SocketCAN header in pcap: id big-endian
    c[1] = static_cast<std::uint8_t>(id >> 16);
    c[2] = static_cast<std::uint8_t>(id >> 8);
    c[3] = static_cast<std::uint8_t>(id);
    c[4] = f.dlc;
    for (int i = 0; i < f.dlc && i < 8; ++i) c[8 + i] = f.data[i];
    std::fwrite(rec, 1, sizeof rec, file_);
    return;
  }
  char line[96];
  int n = std::snprintf(line, sizeof line, "(%llu.%06llu) %s ", static_cast<unsigned long long>(sec),
                        static_cast<unsigned long long>(usec), interface_.c_str());
  n += f.extended ? std::snprintf(line + n, sizeof line - n, "%08X#", static_cast<unsigned>(f.id))
                  : std::snprintf(line + n, sizeof line - n, "%03X#", static_cast<unsigned>(f.id));
  if (f.remote) {
    n += std::snprintf(line + n, sizeof line - n, "R");
  } else {
    for (int i = 0; i < f.dlc && i < 8; ++i) n += std::snprintf(line + n, sizeof line - n, "%02X", f.data[i]);
  }
  line[n++] = '\n';
  std::fwrite(line, 1, static_cast<std::size_t>(n), file_);
}

}  // namespace ftskill::sim
