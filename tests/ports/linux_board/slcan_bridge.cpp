// tests/ports/linux_board/slcan_bridge.cpp — one in-process CAN bus with an SLCAN adapter on a pty
// for each --link, so two programs that each open an SLCAN device (`ftskill run --can slcan:A` as
// the board, `ftskill board --can slcan:B` as the robot's tool) share a bus without SocketCAN.
//
//   slcan_bridge --link PATH --link PATH [--duration S]
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "can_sim/can_sim.hpp"
#include "canio/serial.hpp"
#include "host/host_clock.hpp"
#include "slcan/slcan.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace ftskill;
  std::vector<std::string> links;
  double duration_s = 60;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--link") == 0) links.emplace_back(argv[i + 1]);
    if (std::strcmp(argv[i], "--duration") == 0) duration_s = std::atof(argv[i + 1]);
  }
  if (links.size() < 2 || links.size() > can_sim::SimCanNetwork::kMaxEndpoints) {
    std::fprintf(stderr, "usage: slcan_bridge --link PATH --link PATH ... [--duration S]\n");
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  host::MonotonicClock clock;
  can_sim::SimCanNetwork net(clock);
  std::vector<std::unique_ptr<canio::PtyEndpoint>> ptys;
  std::vector<std::unique_ptr<slcan::SlcanAdapter>> adapters;
  for (std::size_t i = 0; i < links.size(); ++i) {
    ptys.push_back(std::make_unique<canio::PtyEndpoint>());
    ptys.back()->link_to(links[i]);
    adapters.push_back(std::make_unique<slcan::SlcanAdapter>(*ptys.back(), net.endpoint(i)));
  }
  std::printf("bridge ready\n");
  std::fflush(stdout);
  const auto end_us = static_cast<std::uint64_t>(duration_s * 1e6);
  while (g_stop == 0 && clock.now_us() < end_us) {
    for (auto& a : adapters) a->poll();
    clock.sleep_until_us(clock.now_us() + 100);
  }
  std::printf("bridge frames=%llu\n", static_cast<unsigned long long>(net.frames_carried()));
  return 0;
}
