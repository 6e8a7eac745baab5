// ports/linux/canio/capture.hpp — CAN captures that the standard tools read.
//
//   CandumpLogWriter  can-utils candump log, one frame a line, exactly
//                       (1700000000.123456) can0 101#C3010564000001002A
//                     id: 3 upper-case hex digits (standard) or 8 (extended); data upper-case hex;
//                     remote frames "123#R" (with the DLC digit when it is not 0: "123#R8").
//   PcapWriter        libpcap file, LINKTYPE_CAN_SOCKETCAN (227): 16-byte SocketCAN frames, the id
//                     word big-endian with CAN_EFF_FLAG (bit 31) / CAN_RTR_FLAG (bit 30).
//   open_capture()    chooses by the file name: *.log -> candump, *.pcap -> pcap; anything else is
//                     a usage error naming --capture.
//   CapturingCanBus   a CanBus decorator: every frame sent (when the bus took it) and every frame
//                     received goes to the capture, stamped with epoch_us + the clock (tx) or the
//                     receive timestamp (rx).
// Reading a log back is the capture library's (ports/linux/capture/candump_reader.hpp): one
// candump parser for `ftskill can decode`, `ftskill capture` and the tests.
// Timestamps are microseconds; writers print seconds.micros. Host-only; throws on I/O errors.
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "platform/can_bus.hpp"
#include "platform/clock.hpp"

namespace ftskill::canio {

class CaptureWriter {
 public:
  virtual ~CaptureWriter() = default;
  virtual void write(const CanFrame& frame, std::uint64_t timestamp_us) = 0;
  virtual void flush() = 0;
  std::uint64_t frames() const { return frames_; }

 protected:
  std::uint64_t frames_ = 0;
};

// Formats one candump log line (without the newline) into out; returns its length. out must
// hold 64 bytes. Allocation-free so the log writer benchmark measures formatting, not malloc.
std::size_t format_candump_line(const CanFrame& frame, std::uint64_t timestamp_us, const char* interface, char* out);

class CandumpLogWriter final : public CaptureWriter {
 public:
  CandumpLogWriter(const std::string& path, std::string interface);
  void write(const CanFrame& frame, std::uint64_t timestamp_us) override;
  void flush() override;

 private:
  std::ofstream out_;
  std::string path_;
  std::string interface_;
};

class PcapWriter final : public CaptureWriter {
 public:
  static constexpr std::uint32_t kLinkTypeCanSocketCan = 227;
  explicit PcapWriter(const std::string& path);
  void write(const CanFrame& frame, std::uint64_t timestamp_us) override;
  void flush() override;

 private:
  std::ofstream out_;
  std::string path_;
};

std::unique_ptr<CaptureWriter> open_capture(const std::string& path, const std::string& interface = "can0");

class CapturingCanBus final : public CanBus {
 public:
  CapturingCanBus(CanBus& inner, CaptureWriter& capture, const Clock& clock, std::uint64_t epoch_us = 0)
      : inner_(inner), capture_(capture), clock_(clock), epoch_us_(epoch_us) {}
  CanSendResult send(const CanFrame& frame) override;
  bool receive(CanRxFrame& out) override;
  CanCounters counters() const override { return inner_.counters(); }
  bool bus_off() const override { return inner_.bus_off(); }

 private:
  CanBus& inner_;
  CaptureWriter& capture_;
  const Clock& clock_;
  std::uint64_t epoch_us_;
};


}  // namespace ftskill::canio
