// ports/linux/canio/demo.hpp — a deterministic board/robot session on the simulated bus, written
// to a capture: the reference capture for the interop tests (python-can, log2long, tshark,
// the Lua dissector) and for the capture analyser. Every ftskill message appears in it:
//   heartbeats both ways, tool orientation, tare and insert commands, one motion per primitive
//   (X+ .. X-Y-) with acks (one ack withheld once, so a retry with the same sequence shows),
//   wrench telemetry every 10 ms, status every 100 ms, and at the end the robot heartbeat stops:
//   FT_STOP (heartbeat lost) and FT_FAULT (0x8130) follow.
#pragma once

#include <cstdint>

#include "canio/capture.hpp"

namespace ftskill::canio {

struct DemoOptions {
  std::uint8_t node_id = 1;
  std::uint64_t epoch_us = 1700000000000000ull;  // capture time of t = 0
  std::uint32_t duration_ms = 1500;
};

struct DemoResult {
  std::uint64_t frames = 0;
  std::uint32_t motions_acked = 0;
  std::uint32_t retries = 0;
  bool heartbeat_loss_seen = false;
};

DemoResult run_demo(CaptureWriter& capture, const DemoOptions& options);

}  // namespace ftskill::canio
