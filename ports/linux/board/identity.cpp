#include "board/identity.hpp"

#include <cstdio>

namespace ftskill::board {
namespace {

constexpr std::uint8_t kAllRows = (1u << proto::kIdentityRows) - 1u;

void take(const proto::FtIdentity& f, Identity& out) {
  switch (f.row) {
    case 0:
      out.firmware_major = f.firmware_major;
      out.firmware_minor = f.firmware_minor;
      out.firmware_patch = f.firmware_patch;
      out.protocol_version = f.protocol_version;
      out.node_id = f.node_id;
      out.strategy = f.strategy;
      out.monitors = f.monitors;
      break;
    case 1:
      for (std::size_t i = 0; i < proto::kCommitBytes; ++i) out.commit[i] = f.commit[i];
      break;
    case 2:
      out.configuration_flags = f.configuration_flags;
      out.configuration_layout = f.configuration_layout;
      out.configuration_crc = f.configuration_crc;
      break;
    default:
      out.image_count = f.image_count;
      out.max_sector_erases = f.max_sector_erases;
      break;
  }
}

}  // namespace

std::string Identity::firmware_text() const {
  return std::to_string(firmware_major) + "." + std::to_string(firmware_minor) + "." + std::to_string(firmware_patch);
}

std::string Identity::commit_text() const {
  std::string s;
  bool any = false;
  for (std::uint8_t b : commit) {
    char h[3];
    std::snprintf(h, sizeof h, "%02x", static_cast<unsigned>(b));
    s += h;
    any = any || b != 0;
  }
  return any ? s : "unknown";
}

IdentityOutcome read_identity(CanBus& bus, std::uint8_t node_id, const Clock& clock, const std::function<void()>& wait,
                              const ClientSettings& settings, Identity& out) {
  out = Identity{};
  IdentityOutcome r;
  const std::uint32_t identity_id = proto::can_id(proto::MessageKind::kFtIdentity, node_id);
  for (std::uint32_t ask = 0; ask <= settings.max_retries && r.rows != kAllRows; ++ask) {
    proto::RobotCommand c{};
    c.counter = static_cast<std::uint8_t>(ask % (proto::kMaxE2eCounter + 1u));
    c.command = proto::RobotCommandCode::kIdentify;
    CanFrame f;
    if (!ok(proto::encode(c, node_id, f))) {
      r.message = "cannot encode ROBOT_COMMAND identify for node " + std::to_string(node_id);
      return r;
    }
    const std::uint64_t deadline = clock.now_us() + settings.answer_timeout_us;
    while (bus.send(f) != CanSendResult::kSent) {
      if (clock.now_us() >= deadline) {
        r.message = "cannot send ROBOT_COMMAND identify: the transmit queue stayed full";
        return r;
      }
      wait();
    }
    ++r.asks;
    while (r.rows != kAllRows && clock.now_us() < deadline) {
      CanRxFrame rx;
      bool any = false;
      while (bus.receive(rx)) {
        any = true;
        proto::FtIdentity row{};
        if (rx.frame.extended || rx.frame.id != identity_id) continue;
        if (proto::decode(rx.frame, node_id, row) != proto::DecodeResult::kOk) continue;
        take(row, out);
        r.rows = static_cast<std::uint8_t>(r.rows | (1u << row.row));
      }
      if (!any) wait();
    }
  }
  r.ok = r.rows == kAllRows;
  if (!r.ok) {
    std::string missing;
    for (std::uint8_t row = 0; row < proto::kIdentityRows; ++row) {
      if ((r.rows & (1u << row)) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(row);
    }
    r.message = "timeout: the board did not send FT_IDENTITY row" + std::string(missing.size() > 1 ? "s " : " ") +
                missing + " after identify (" + std::to_string(r.asks) + " asks, " +
                std::to_string(settings.answer_timeout_us / 1000) + " ms each)";
  }
  return r;
}

}  // namespace ftskill::board
