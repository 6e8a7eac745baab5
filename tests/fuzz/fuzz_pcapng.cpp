// tests/fuzz/fuzz_pcapng.cpp — libFuzzer target: the pcapng reader. Inputs are taken as they are
// when they start with a section header; otherwise a little-endian section header and one CAN
// interface are put in front so the fuzzer reaches the packet blocks: the first byte picks the
// interface's link type (227, 113, 276) and the SocketCAN id order (auto, network, host).
// Needs: ftskill_capture. Invariants: no crash, frames within limits.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "capture/frame_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill::capture;
  static const std::uint8_t kPrefix[] = {
      0x0A, 0x0D, 0x0D, 0x0A, 28, 0, 0, 0, 0x4D, 0x3C, 0x2B, 0x1A, 1, 0, 0, 0,  // SHB, LE
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 28, 0, 0, 0,
      1, 0, 0, 0, 20, 0, 0, 0, 227, 0, 0, 0, 0, 0, 0, 0, 20, 0, 0, 0};  // IDB, link 227
  std::string file;
  ReadOptions options;
  if (size < 4 || std::memcmp(data, kPrefix, 4) != 0) {
    file.assign(reinterpret_cast<const char*>(kPrefix), sizeof kPrefix);
    if (size > 0) {
      static const std::uint16_t kLinks[4] = {227, 113, 276, 227};
      const std::uint16_t link = kLinks[data[0] & 3];
      file[36] = static_cast<char>(link & 0xFF);
      file[37] = static_cast<char>(link >> 8);
      options.id_order = static_cast<SocketCanIdOrder>(((data[0] >> 2) & 3) % 3);
      ++data;
      --size;
    }
  }
  file.append(reinterpret_cast<const char*>(data), size);
  const int fd = memfd_create("fuzz_pcapng", 0);
  if (fd < 0) return 0;
  if (::write(fd, file.data(), file.size()) != static_cast<ssize_t>(file.size())) {
    ::close(fd);
    return 0;
  }
  ::lseek(fd, 0, SEEK_SET);
  IssueLog issues;
  auto src = open_capture_fd(fd, true, "fuzz", 0, issues, 4096, options);  // small buffer: many boundary crossings
  CaptureFrame f;
  while (src->next(f)) {
    if (f.len > CaptureFrame::kMaxData) std::abort();
  }
  return 0;
}
