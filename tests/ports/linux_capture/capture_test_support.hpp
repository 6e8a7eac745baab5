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
