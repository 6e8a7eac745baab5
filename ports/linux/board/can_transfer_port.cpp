#include "board/can_transfer_port.hpp"

#include <ctime>
#include <utility>

namespace ftskill::board {

CanTransferPort::CanTransferPort(CanBus& bus, std::uint8_t node_id, std::function<void()> service,
                                 std::uint32_t idle_us)
    : bus_(bus), node_id_(node_id), service_(std::move(service)), idle_us_(idle_us) {}

bool CanTransferPort::send(const proto::RobotTransfer& m) {
  CanFrame f;
  if (!ok(proto::encode(m, node_id_, f))) {
    ++counters_.send_refused;
    return false;
  }
  if (bus_.send(f) != CanSendResult::kSent) {
    ++counters_.send_refused;
    if (service_) service_();
    return false;
  }
  ++counters_.sent;
  if (service_) service_();
  return true;
}

bool CanTransferPort::receive(proto::FtTransfer& out) {
  if (service_) service_();
  CanRxFrame rx;
  while (bus_.receive(rx)) {
    if (rx.frame.extended || rx.frame.id != proto::can_id(proto::MessageKind::kFtTransfer, node_id_)) {
      ++counters_.other;
      continue;
    }
    if (proto::decode(rx.frame, node_id_, out) != proto::DecodeResult::kOk) {
      ++counters_.malformed;
      continue;
    }
    ++counters_.received;
    return true;
  }
  return false;
}

void CanTransferPort::wait() {
  if (service_) service_();
  timespec t{0, static_cast<long>(idle_us_) * 1000L};
  nanosleep(&t, nullptr);
}

}  // namespace ftskill::board
