// tests/fuzz/fuzz_pcap.cpp — libFuzzer target: the pcap reader (LINKTYPE_CAN_SOCKETCAN, the
// cooked LINUX_SLL and SLL2, and the exported-PDU link type tshark writes). The first input byte
// picks the file header (byte order, micro/nanoseconds, link type 227, 252, 113 or 276) and the
// SocketCAN id order (auto, network, host) so the fuzzer spends its time in the records and in
// the frames held while the id order is detected.
// Needs: ftskill_capture. Invariants: no crash, frames within limits, a source never yields after
// it said it ended.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "capture/frame_source.hpp"

namespace {
void put32(std::string& s, std::uint32_t v, bool big) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>(big ? (v >> (24 - 8 * i)) : (v >> (8 * i)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill::capture;
  if (size == 0) return 0;
  const bool big = data[0] & 1, nanos = data[0] & 2;
  static const std::uint32_t kLinks[4] = {227, 252, 113, 276};
  const std::uint32_t link = kLinks[(data[0] >> 2) & 3];
  ReadOptions options;
  options.id_order = static_cast<SocketCanIdOrder>(((data[0] >> 4) & 3) % 3);
  std::string file;
  put32(file, nanos ? 0xA1B23C4Du : 0xA1B2C3D4u, big);
  put32(file, big ? 0x00020004u : 0x00040002u, big);
  put32(file, 0, big);
  put32(file, 0, big);
  put32(file, 65535, big);
  put32(file, link, big);
  file.append(reinterpret_cast<const char*>(data + 1), size - 1);
  const int fd = memfd_create("fuzz_pcap", 0);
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
    if (f.len > CaptureFrame::kMaxData || (!f.fd && f.kind == FrameKind::kData && f.len > 8)) std::abort();
  }
  if (src->next(f)) std::abort();
  return 0;
}
