// tests/ports/linux_board/board_responder.cpp — a stand-in board for the `ftskill board` tests: the
// board's transfer engine (firmware/transfer) over a RAM store (ram_board.hpp), on an in-process
// bus bridged to an SLCAN pty (as `ftskill can slcan-adapter` does), so the command is tested over
// the same SLCAN path a USB adapter takes.
//
//   board_responder --link PATH [--node N] [--duration S]
//
// Kinds taken, with the board's layouts (docs/board.md, "Images over CAN"): 1 (knowledge base in
// the provisioning form, layout 0x0602, checked as the board's strategy checks it), 3
// (configuration, layout config::kImageFormat, checked by config::parse at commit; refused
// "configuration mismatch" with the check's code as detail), 8 (key, never read back).
// Prints "responder ready" once the link exists; at the end the engine's counters.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "can_sim/can_sim.hpp"
#include "canio/serial.hpp"
#include "config/board_config.hpp"
#include "host/host_clock.hpp"
#include "core/bytes.hpp"
#include "kb/kb.hpp"
#include "nnc/nnc_strategy.hpp"
#include "ports/linux_board/ram_board.hpp"
#include "proto/messages.hpp"
#include "slcan/slcan.hpp"
#include "transfer/transfer.hpp"

namespace {

using namespace ftskill;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

class NeverBusy final : public transfer::BusyPredicate {
 public:
  bool robot_moving() const override { return false; }
};

// As the board's owners check a complete image: kind 1 the provisioning form (the KB image's
// length, then the image), kind 3 config::parse.
transfer::Verdict check(std::uint8_t kind, const test::RamBoard::Bytes& image) {
  if (kind == 1) {
    const std::uint32_t n = image.size() >= 4 ? get_le32(image.data()) : 0;
    auto base = std::make_unique<kb::KnowledgeBase>();
    if (image.size() < 4 || n != image.size() - 4 || base->parse(image.data() + 4, n) != kb::ImageError::kOk) {
      return transfer::refuse(proto::TransferRefusal::kLayoutVersion, nnc::kPersistLayoutKbOnly);
    }
  }
  if (kind == 3) {
    config::BoardConfig c;
    const config::ImageResult r = config::parse(image.data(), image.size(), c);
    if (!r.ok()) return transfer::refuse(proto::TransferRefusal::kConfigurationMismatch, static_cast<std::uint32_t>(r.check));
  }
  return transfer::accept();
}

}  // namespace

int main(int argc, char** argv) {
  std::string link;
  int node = 1;
  double duration_s = 60;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--link") == 0) link = argv[i + 1];
    if (std::strcmp(argv[i], "--node") == 0) node = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--duration") == 0) duration_s = std::atof(argv[i + 1]);
  }
  if (link.empty() || !proto::valid_node_id(static_cast<std::uint8_t>(node))) {
    std::fprintf(stderr, "usage: board_responder --link PATH [--node 1..15] [--duration S]\n");
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const auto id = static_cast<std::uint8_t>(node);

  host::MonotonicClock clock;
  can_sim::SimCanNetwork net(clock);
  canio::PtyEndpoint pty;
  pty.link_to(link);
  slcan::SlcanAdapter adapter(pty, net.endpoint(0));
  CanBus& bus = net.endpoint(1);

  test::RamBoard store;
  store.capacities = {{1, static_cast<std::uint32_t>(kb::kMaxImageSize)},
                      {3, static_cast<std::uint32_t>(config::kImageSize)},
                      {test::RamBoard::kKey, 64}};
  store.layouts = {{1, nnc::kPersistLayoutKbOnly}, {3, config::kImageFormat}};
  store.check = check;
  NeverBusy busy;
  transfer::ImageTransfer engine(store, store, busy, transfer::TransferSettings{});

  std::printf("responder ready link=%s node=%d\n", link.c_str(), node);
  std::fflush(stdout);
  const auto end_us = static_cast<std::uint64_t>(duration_s * 1e6);
  while (g_stop == 0 && clock.now_us() < end_us) {
    adapter.poll();
    CanRxFrame rx;
    while (bus.receive(rx)) {
      proto::RobotTransfer m{};
      if (proto::decode(rx.frame, id, m) == proto::DecodeResult::kOk) engine.on_robot(m, clock.now_us());
    }
    engine.poll(clock.now_us());
    proto::FtTransfer a{};
    while (engine.take_answer(a)) {
      CanFrame f;
      if (ok(proto::encode(a, id, f))) (void)bus.send(f);
    }
    adapter.poll();
    clock.sleep_until_us(clock.now_us() + 200);
  }
  const transfer::TransferCounters& c = engine.counters();
  std::printf("responder writes=%u reads=%u lists=%u timeouts=%u out_of_order=%d\n", c.writes_committed,
              c.reads_completed, c.lists, c.timeouts, store.out_of_order_writes);
  return 0;
}
