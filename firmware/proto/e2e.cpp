#include "proto/e2e.hpp"

#include "core/contract.hpp"
#include "core/crc.hpp"

namespace ftskill::proto {

std::uint8_t e2e_crc(std::uint16_t data_id, const std::uint8_t* data, std::uint8_t dlc) {
  FTSKILL_EXPECT(dlc >= 2 && dlc <= CanFrame::kMaxDlc);
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFu),
                                    static_cast<std::uint8_t>(data_id >> 8)};
  std::uint8_t crc = crc8_j1850_update(0x00, id_bytes, 2);
  return crc8_j1850_update(crc, data + 1, static_cast<std::size_t>(dlc - 1));
}

void e2e_protect(CanFrame& frame, std::uint8_t counter) {
  FTSKILL_EXPECT(counter <= 14);
  frame.data[1] = static_cast<std::uint8_t>((frame.data[1] & 0xF0u) | counter);
  frame.data[0] = e2e_crc(static_cast<std::uint16_t>(frame.id), frame.data, frame.dlc);
}

bool e2e_crc_ok(const CanFrame& frame) {
  if (frame.dlc < 2 || frame.dlc > CanFrame::kMaxDlc) return false;
  return frame.data[0] == e2e_crc(static_cast<std::uint16_t>(frame.id), frame.data, frame.dlc);
}

CounterVerdict E2eCounterCheck::check(std::uint8_t counter) {
  FTSKILL_EXPECT(counter <= 14);
  if (!has_reference_) {
    has_reference_ = true;
    last_ = counter;
    sync_run_ = 0;
    return CounterVerdict::kInitial;
  }
  const std::uint8_t delta = static_cast<std::uint8_t>((counter + 15 - last_) % 15);
  if (delta >= 1 && delta <= max_delta_) {
    last_ = counter;
    sync_run_ = 0;
    return delta == 1 ? CounterVerdict::kOk : CounterVerdict::kOkSomeLost;
  }
  // Refused. Count a run of refused frames that follow each other by +1 (a sender that restarted).
  const bool follows = sync_run_ > 0 && counter == static_cast<std::uint8_t>((last_seen_ + 1) % 15);
  sync_run_ = static_cast<std::uint8_t>(follows ? sync_run_ + 1 : 1);
  last_seen_ = counter;
  if (sync_run_ > sync_frames_) {
    last_ = counter;
    sync_run_ = 0;
    return CounterVerdict::kResync;
  }
  return delta == 0 ? CounterVerdict::kRepeated : CounterVerdict::kWrongSequence;
}

}  // namespace ftskill::proto
