// tests/ports/linux_capture/capture_test_support.hpp — temp files and frame helpers for the
// capture suites.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "capture/frame_source.hpp"
#include "platform/can_frame.hpp"

namespace capture_test {

// A file that is deleted when the object goes.
class TempFile {
 public:
  explicit TempFile(const std::string& bytes) {
    char name[] = "/tmp/ftskill_capture_test_XXXXXX";
    const int fd = ::mkstemp(name);
    path_ = name;
    std::size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
      if (n <= 0) break;
      off += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct ReadResult {
  std::vector<ftskill::capture::CaptureFrame> frames;
  std::string format;
};

inline ReadResult read_all(const std::string& bytes, ftskill::capture::IssueLog& issues) {
  TempFile f(bytes);
  auto src = ftskill::capture::open_capture(f.path(), 0, issues);
  ReadResult r;
  r.format = src->format();
  ftskill::capture::CaptureFrame fr;
  while (src->next(fr)) r.frames.push_back(fr);
  return r;
}

// Little- and big-endian writers for building binary captures by hand.
inline void put16(std::string& s, std::uint16_t v, bool big) {
  if (big) {
    s += static_cast<char>(v >> 8);
    s += static_cast<char>(v & 0xFF);
  } else {
    s += static_cast<char>(v & 0xFF);
    s += static_cast<char>(v >> 8);
  }
}
inline void put32(std::string& s, std::uint32_t v, bool big) {
  if (big) {
    put16(s, static_cast<std::uint16_t>(v >> 16), true);
    put16(s, static_cast<std::uint16_t>(v & 0xFFFF), true);
  } else {
    put16(s, static_cast<std::uint16_t>(v & 0xFFFF), false);
    put16(s, static_cast<std::uint16_t>(v >> 16), false);
  }
}
// The 16-byte LINKTYPE_CAN_SOCKETCAN record (id word big-endian as libpcap writes it).
inline std::string socketcan(std::uint32_t id_word, const std::vector<std::uint8_t>& data, std::uint8_t fd_flags = 0) {
  std::string s;
  put32(s, id_word, true);
  s += static_cast<char>(data.size());
  s += static_cast<char>(fd_flags);
  s += '\0';
  s += '\0';
  for (auto b : data) s += static_cast<char>(b);
  while (s.size() < 16) s += '\0';
  return s;
}
// The same with the id word in little-endian order, as some writers leave it (host byte order).
inline std::string socketcan_le(std::uint32_t id_word, const std::vector<std::uint8_t>& data, std::uint8_t fd_flags = 0) {
  std::string s = socketcan(id_word, data, fd_flags);
  for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)] = static_cast<char>(id_word >> (8 * i));
  return s;
}
// A LINKTYPE_LINUX_SLL (113) cooked header: packet type (0 to us, 4 outgoing), ARPHRD_CAN (280),
// protocol (0x000C ETH_P_CAN, 0x000D ETH_P_CANFD, 0x0800 IPv4 ...), all big-endian.
inline std::string sll_header(std::uint16_t packet_type, std::uint16_t protocol) {
  std::string s;
  put16(s, packet_type, true);
  put16(s, 280, true);
  put16(s, 0, true);
  s += std::string(8, '\0');
  put16(s, protocol, true);
  return s;
}
// A LINKTYPE_LINUX_SLL2 (276) cooked header.
inline std::string sll2_header(std::uint8_t packet_type, std::uint16_t protocol, std::uint32_t ifindex = 3) {
  std::string s;
  put16(s, protocol, true);
  put16(s, 0, true);
  put32(s, ifindex, true);
  put16(s, 280, true);
  s += static_cast<char>(packet_type);
  s += '\0';
  s += std::string(8, '\0');
  return s;
}
inline std::string pcap_header(bool big, bool nanos, std::uint32_t link = 227) {
  std::string s;
  put32(s, nanos ? 0xA1B23C4Du : 0xA1B2C3D4u, big);
  put16(s, 2, big);
  put16(s, 4, big);
  put32(s, 0, big);
  put32(s, 0, big);
  put32(s, 65535, big);
  put32(s, link, big);
  return s;
}
inline std::string pcap_record(bool big, std::uint32_t sec, std::uint32_t frac, const std::string& payload) {
  std::string s;
  put32(s, sec, big);
  put32(s, frac, big);
  put32(s, static_cast<std::uint32_t>(payload.size()), big);
  put32(s, static_cast<std::uint32_t>(payload.size()), big);
  return s + payload;
}

}  // namespace capture_test
