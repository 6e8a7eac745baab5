// tests/fuzz/fuzz_pcapng.cpp — libFuzzer target: the pcapng reader. Inputs are taken as they are
// when they start with a section header; otherwise a little-endian section header and one CAN
// interface (link type 227) are put in front so the fuzzer reaches the packet blocks.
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
  if (size < 4 || std::memcmp(data, kPrefix, 4) != 0) file.assign(reinterpret_cast<const char*>(kPrefix), sizeof kPrefix);
  file.append(reinterpret_cast<const char*>(data), size);
  const int fd = memfd_create("fuzz_pcapng", 0);
  if (fd < 0) return 0;
  if (::write(fd, file.data(), file.size()) != static_cast<ssize_t>(file.size())) {
    ::close(fd);
    return 0;
  }
  ::lseek(fd, 0, SEEK_SET);
  IssueLog issues;
  auto src = open_capture_fd(fd, true, "fuzz", 0, issues, 4096);  // small buffer: many boundary crossings
  CaptureFrame f;
  while (src->next(f)) {
    if (f.len > CaptureFrame::kMaxData) std::abort();
  }
  return 0;
}
