// firmware/proto/e2e.hpp — AUTOSAR E2E profile 1 style protection for FT_MOTION, FT_STOP and
// ROBOT_COMMAND.
//
// Layout (profile 1 default): byte 0 = CRC, low nibble of byte 1 = alive counter 0..14, the high
// nibble of byte 1 is reserved (0). The CRC is CRC-8 SAE J1850 (poly 0x1D) with init 0x00 and no
// final XOR — what profile 1 computes when it calls Crc_CalculateCRC8 with start value 0xFF,
// IsFirstCall = FALSE and XORs with 0xFF — over: Data ID low byte, Data ID high byte (mode BOTH),
// then bytes 1..dlc-1 of the frame. The Data ID is the frame's 11-bit identifier.
// Vector (profile 1 test suites): Data ID 0x123, 8 zero bytes, counter 0 -> CRC 0xCC; counter 1 -> 0x91.
//
// E2eCounterCheck is the receiver's state machine (profile 1's E2E_P01Check, simplified):
//   delta = (received - last accepted) mod 15
//   first frame (or after reset())      -> accepted (kInitial), becomes the reference
//   delta == 0                          -> kRepeated, refused
//   1 <= delta <= max_delta             -> kOk (delta > 1 means frames were lost: kOkSomeLost)
//   otherwise                           -> kWrongSequence, refused; but after `sync_frames`
//                                          consecutive refused frames whose counters follow each
//                                          other by +1, the next in-order one is accepted (kResync)
//                                          and becomes the reference (a sender that restarted).
// Cost: O(dlc) per CRC (table look-up per byte), O(1) per counter check; no allocation.
#pragma once

#include <cstdint>

#include "platform/can_frame.hpp"

namespace ftskill::proto {

// CRC over Data ID (low, high) and data bytes 1..dlc-1. dlc must be 2..8 (contract).
std::uint8_t e2e_crc(std::uint16_t data_id, const std::uint8_t* data, std::uint8_t dlc);

// Write counter (0..14, contract) and CRC into a frame whose other bytes are final.
void e2e_protect(CanFrame& frame, std::uint8_t counter);
// CRC check only (the counter is checked by E2eCounterCheck). False for dlc < 2.
bool e2e_crc_ok(const CanFrame& frame);
inline std::uint8_t e2e_counter(const CanFrame& frame) { return static_cast<std::uint8_t>(frame.data[1] & 0x0Fu); }

// Sender side: 0, 1, ..., 14, 0, ...
class E2eCounter {
 public:
  std::uint8_t next() {
    const std::uint8_t c = value_;
    value_ = static_cast<std::uint8_t>(value_ == 14 ? 0 : value_ + 1);
    return c;
  }
  std::uint8_t peek() const { return value_; }

 private:
  std::uint8_t value_ = 0;
};

enum class CounterVerdict : std::uint8_t { kInitial, kOk, kOkSomeLost, kResync, kRepeated, kWrongSequence };
constexpr bool accepted(CounterVerdict v) {
  return v == CounterVerdict::kInitial || v == CounterVerdict::kOk || v == CounterVerdict::kOkSomeLost ||
         v == CounterVerdict::kResync;
}

class E2eCounterCheck {
 public:
  // max_delta 1..14: how many counter steps may be skipped (lost frames) and still be accepted.
  // sync_frames >= 1: consecutive in-order frames after a wrong sequence needed to re-synchronise.
  explicit E2eCounterCheck(std::uint8_t max_delta = 3, std::uint8_t sync_frames = 2)
      : max_delta_(max_delta), sync_frames_(sync_frames) {}

  // counter must be 0..14 (decode() refuses 15 earlier).
  CounterVerdict check(std::uint8_t counter);
  // Forget the reference: the next frame is accepted as kInitial (after a heartbeat loss, say).
  void reset() { has_reference_ = false; sync_run_ = 0; }

 private:
  std::uint8_t max_delta_;
  std::uint8_t sync_frames_;
  bool has_reference_ = false;
  std::uint8_t last_ = 0;      // last accepted counter
  std::uint8_t last_seen_ = 0; // last refused counter (re-synchronisation run)
  std::uint8_t sync_run_ = 0;
};

}  // namespace ftskill::proto
