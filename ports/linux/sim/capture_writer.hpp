// ports/linux/sim/capture_writer.hpp — writes every frame seen on the simulated bus as a capture
// (DESIGN.md §4.3): candump log (.log: `(SECONDS.MICROS) can0 ID#DATA`) or pcap (.pcap:
// LINKTYPE_CAN_SOCKETCAN 227, 16-byte SocketCAN header, id big-endian). Timestamps are the
// simulated clock plus a fixed epoch, so the same run gives the same bytes. Host only.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "platform/can_frame.hpp"

namespace ftskill::sim {

class CaptureWriter {
 public:
  static constexpr std::uint64_t kEpochSeconds = 1700000000;  // fixed: deterministic files

  // Format from the extension: ".pcap" -> pcap, anything else -> candump log. Throws
  // std::runtime_error naming the path when it cannot be opened.
  explicit CaptureWriter(const std::string& path, const std::string& interface = "can0");
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  void write(const CanFrame& frame, std::uint64_t timestamp_us);
  std::uint64_t frames() const { return frames_; }
  bool pcap() const { return pcap_; }

 private:
  std::FILE* file_ = nullptr;
  std::string interface_;
  bool pcap_ = false;
  std::uint64_t frames_ = 0;
};

}  // namespace ftskill::sim
