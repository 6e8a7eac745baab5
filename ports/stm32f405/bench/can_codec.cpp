// QEMU instruction counts of the CAN codec (firmware/proto) and the SLCAN line codec
// (drivers/slcan): encode FT_MOTION (E2E: CRC over 9 bytes), encode FT_WRENCH_FORCE, decode
// ROBOT_COMMAND (E2E), decode ROBOT_HEARTBEAT, decode_any of an FT_MOTION, and SLCAN format and
// parse of an 8-byte frame. Goals: codec figures under 400 instructions, so 4,000 frames/s (a
// fully loaded 500 kbit/s bus) costs under 1 % of the 168 MHz core; SLCAN (QEMU image only, on a
// USART) under 600. QEMU instruction counts, not Cortex-M4 cycles.
#include <cstdint>

#include "bench.hpp"
#include "proto/messages.hpp"
#include "slcan/slcan_codec.hpp"

using namespace ftskill;

namespace {
volatile std::uint32_t g_sink = 0;
}

void bench_run() {
  constexpr std::uint32_t kN = 1000;
  CanFrame f;
  std::uint32_t failures = 0;
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      const proto::FtMotion msg{static_cast<std::uint8_t>(i % 15), MotionPrimitive::kZMinus, proto::MotionPhase::kInsertion,
                                100, static_cast<std::uint16_t>(i)};
      failures += proto::encode(msg, 1, f) == Status::kOk ? 0u : 1u;
      g_sink = g_sink + f.data[0];
    }
    bench::report("can.encode.ft_motion", m.instructions(), kN);
  }
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      const proto::FtWrenchForce msg{static_cast<std::int16_t>(i), -200, 1000, static_cast<std::uint16_t>(i)};
      failures += proto::encode(msg, 1, f) == Status::kOk ? 0u : 1u;
      g_sink = g_sink + f.data[1];
    }
    bench::report("can.encode.ft_wrench_force", m.instructions(), kN);
  }
  CanFrame cmd;
  failures += proto::encode(proto::RobotCommand{3, proto::RobotCommandCode::kInsert, 0, 25000}, 1, cmd) == Status::kOk ? 0u : 1u;
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      proto::RobotCommand out{};
      failures += proto::decode(cmd, 1, out) == proto::DecodeResult::kOk ? 0u : 1u;
      g_sink = g_sink + out.argument;
    }
    bench::report("can.decode.robot_command", m.instructions(), kN);
  }
  CanFrame hb;
  failures += proto::encode(proto::RobotHeartbeat{1, 7}, 1, hb) == Status::kOk ? 0u : 1u;
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      proto::RobotHeartbeat out{};
      failures += proto::decode(hb, 1, out) == proto::DecodeResult::kOk ? 0u : 1u;
      g_sink = g_sink + out.alive;
    }
    bench::report("can.decode.robot_heartbeat", m.instructions(), kN);
  }
  CanFrame motion;
  failures += proto::encode(proto::FtMotion{1, MotionPrimitive::kXPlusYMinus, proto::MotionPhase::kAlignment, 100, 9}, 1,
                            motion) == Status::kOk ? 0u : 1u;
  {
    static proto::AnyMessage any;
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      failures += proto::decode_any(motion, 1, any) == proto::DecodeResult::kOk ? 0u : 1u;
      g_sink = g_sink + any.motion.sequence;
    }
    bench::report("can.decode_any.ft_motion", m.instructions(), kN);
  }
  char line[slcan::kMaxLine + 1];
  std::size_t len = 0;
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      len = slcan::format_frame(motion, line, sizeof line);
      g_sink = g_sink + static_cast<std::uint32_t>(len);
    }
    bench::report("slcan.format.8_bytes", m.instructions(), kN);
  }
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      CanFrame back;
      failures += slcan::parse_frame(line, len - 1, back) == slcan::ParseResult::kOk ? 0u : 1u;
      g_sink = g_sink + back.data[0];
    }
    bench::report("slcan.parse.8_bytes", m.instructions(), kN);
  }
  bench::print_line(failures == 0 ? "bench can.selfcheck failures=0\n" : "bench can.selfcheck failures=NONZERO\n");
}
