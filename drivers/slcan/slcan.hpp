// drivers/slcan/slcan.hpp — CAN over a Lawicel SLCAN serial line, both ends.
//
//   SlcanBus      the host end: a CanBus that drives an SLCAN adapter (CANUSB, CANable, the QEMU
//                 board image, our own SlcanAdapter) over a SerialPort. `ftskill --can
//                 slcan:/dev/ttyACM0` uses it.
//   SlcanAdapter  the adapter end: answers SLCAN commands arriving on a SerialPort and bridges the
//                 frames to and from a CanBus (the simulated bus on the host, so python-can's
//                 slcan interface or any SLCAN tool can join a simulation over a pty).
//
// Both are board-capable: no heap, fixed buffers, never block. Bytes go out through a 512-byte
// transmit ring, a whole line or nothing; the serial port is serviced on every call.
// Thread model: one caller; the SerialPort may be filled by an interrupt.
// Cost: every call is bounded: at most kMaxBytesPerService bytes read, kRxFrames frames held.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/ring.hpp"
#include "platform/can_bus.hpp"
#include "platform/clock.hpp"
#include "platform/serial_port.hpp"
#include "platform/status.hpp"
#include "slcan/slcan_codec.hpp"

namespace ftskill::slcan {

// A byte ring in front of a SerialPort: put() takes a whole line or nothing.
class SerialTx {
 public:
  static constexpr std::size_t kCapacity = 512;
  explicit SerialTx(SerialPort& port) : port_(port) {}
  [[nodiscard]] bool put(const char* bytes, std::size_t n);
  void flush();  // hands as many bytes to the port as it takes
  std::size_t pending() const { return size_; }

 private:
  SerialPort& port_;
  std::uint8_t ring_[kCapacity] = {};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

struct SlcanCounters {
  std::uint32_t ok_replies = 0;     // CR
  std::uint32_t tx_acks = 0;        // z / Z
  std::uint32_t error_replies = 0;  // BEL
  std::uint32_t other_lines = 0;    // V / N / F replies and anything unrecognised
  std::uint32_t status_flags = 0;   // OR of every Fxx reply seen
};

class SlcanBus final : public CanBus {
 public:
  static constexpr std::size_t kRxFrames = 32;
  static constexpr std::size_t kMaxBytesPerService = 256;

  SlcanBus(SerialPort& port, const Clock& clock) : port_(port), clock_(clock), tx_(port) {}

  // Sends "C", "Sn", "O" (closing first resets a half-open adapter). kInvalidArgument when the
  // bit rate has no Sn code (see kBitrates); kFull when the transmit ring cannot take the lines.
  Status open(std::uint32_t bitrate);
  Status close();
  // Asks for the status flags ("F"); the reply lands in slcan_counters().status_flags.
  Status request_status();

  CanSendResult send(const CanFrame& frame) override;  // kError before open() or for invalid frames
  bool receive(CanRxFrame& out) override;
  CanCounters counters() const override { return counters_; }
  bool bus_off() const override { return false; }  // SLCAN reports no bus state; see F flags

  // Reads and parses what the adapter sent. receive() and send() call it too.
  void service();
  const SlcanCounters& slcan_counters() const { return slcan_counters_; }
  bool is_open() const { return open_; }

 private:
  void handle_line();

  SerialPort& port_;
  const Clock& clock_;
  SerialTx tx_;
  SlcanLineAssembler lines_;
  Ring<CanRxFrame, kRxFrames> rx_;
  bool open_ = false;
  CanCounters counters_;
  SlcanCounters slcan_counters_;
};

// The adapter end. Commands (CR-terminated) and replies:
//   Sn (n 0..8)   set bit rate; only while closed   -> CR, else BEL
//   O / C         open / close the channel          -> CR (O when already open: BEL)
//   tiiil.. etc.  transmit (channel open)           -> z (t, r) / Z (T, R), BEL when closed,
//                                                      malformed or refused by the bus
//   V             version                           -> V1013
//   N             serial number                     -> NFT01
//   F             status flags                      -> Fxx (bit 1: a frame was lost to a full
//                                                      serial ring, bit 3: CAN bus overrun,
//                                                      bit 7: bus off / bus errors), then cleared
//   Z0 / Z1       received-frame timestamps off/on  -> CR
//   anything else                                   -> BEL
// Frames received on the bus while open are written as t/T/r/R lines (with ssss when Z1).
class SlcanAdapter {
 public:
  static constexpr std::size_t kMaxBytesPerPoll = 256;
  static constexpr std::size_t kMaxFramesPerPoll = 16;

  // Timestamps of Z1 lines come from the bus's receive timestamps.
  SlcanAdapter(SerialPort& port, CanBus& bus) : port_(port), bus_(bus), tx_(port) {}

  // Serves commands from the port and forwards frames from the bus. Bounded per call.
  void poll();

  bool is_open() const { return open_; }
  std::uint32_t bitrate() const { return bitrate_; }
  std::uint32_t commands() const { return commands_; }
  std::uint32_t refused_commands() const { return refused_; }
  std::uint32_t frames_to_serial() const { return frames_out_; }
  std::uint32_t frames_to_bus() const { return frames_in_; }
  std::uint32_t overlong_lines() const { return lines_.overlong_lines(); }

 private:
  void handle_command(const char* line, std::size_t len);
  void reply(const char* text, std::size_t n);

  SerialPort& port_;
  CanBus& bus_;
  SerialTx tx_;
  SlcanLineAssembler lines_;
  bool open_ = false;
  bool timestamps_ = false;
  std::uint32_t bitrate_ = 500000;
  std::uint8_t flags_ = 0;
  std::uint32_t commands_ = 0;
  std::uint32_t refused_ = 0;
  std::uint32_t frames_out_ = 0;
  std::uint32_t frames_in_ = 0;
};

}  // namespace ftskill::slcan
