// platform/can_frame.hpp — the one CAN frame type (classic CAN 2.0A/B, up to 8 data bytes).
//
// Frame layouts live in firmware/proto and docs/ftskill.dbc; this type only carries bytes.
#pragma once

#include <cstdint>

namespace ftskill {

struct CanFrame {
  static constexpr std::uint32_t kMaxStandardId = 0x7FFu;
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFu;
  static constexpr std::uint8_t kMaxDlc = 8;

  std::uint32_t id = 0;    // 11-bit (standard) or 29-bit (extended) identifier
  bool extended = false;   // IDE
  bool remote = false;     // RTR: no data bytes are carried, dlc is the requested length
  std::uint8_t dlc = 0;    // 0..8
  std::uint8_t data[kMaxDlc] = {};

  // True when id, dlc and flags are within the classic CAN limits.
  constexpr bool valid() const {
    return dlc <= kMaxDlc && id <= (extended ? kMaxExtendedId : kMaxStandardId);
  }
};

// A received frame with the time it was taken off the bus (receiver's clock, microseconds).
struct CanRxFrame {
  CanFrame frame;
  std::uint64_t timestamp_us = 0;
};

constexpr bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.extended != b.extended || a.remote != b.remote || a.dlc != b.dlc) return false;
  if (a.remote) return true;
  for (std::uint8_t i = 0; i < a.dlc && i < CanFrame::kMaxDlc; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}
constexpr bool operator!=(const CanFrame& a, const CanFrame& b) { return !(a == b); }

}  // namespace ftskill
