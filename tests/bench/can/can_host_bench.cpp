// Host throughput of the CAN capture and SLCAN paths: frames per second through
//   slcan.parse     SlcanLineAssembler + parse_frame over a stream of 8-byte "t" lines
//   candump.write   CandumpLogWriter (format + buffered file write) to a file
//   pcap.write      PcapWriter to a file
//   codec.decode    proto::decode_any of a mix of ftskill frames
// Usage: can_host_bench [FRAMES] [SCRATCH_DIR]; prints "bench NAME frames_per_s=X frames=N".
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "canio/capture.hpp"
#include "proto/messages.hpp"
#include "slcan/slcan_codec.hpp"

using namespace ftskill;
using SteadyClock = std::chrono::steady_clock;

namespace {

double seconds_since(SteadyClock::time_point t0) { return std::chrono::duration<double>(SteadyClock::now() - t0).count(); }

void report(const char* name, std::size_t frames, double s, std::size_t ok) {
  std::printf("bench %s frames_per_s=%.0f frames=%zu ok=%zu\n", name, static_cast<double>(frames) / s, frames, ok);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 1000000;
  const std::string dir = argc > 2 ? argv[2] : "/tmp";
  std::vector<CanFrame> frames(256);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    proto::FtMotion m{static_cast<std::uint8_t>(i % 15), static_cast<MotionPrimitive>(i % 12), proto::MotionPhase::kAlignment,
                      100, static_cast<std::uint16_t>(i)};
    if (i % 2 == 1) {
      (void)proto::encode(proto::make_force(Wrench{1.0f, -2.0f, static_cast<float>(i), 0, 0, 0, 0}, static_cast<std::uint16_t>(i)), 1,
                          frames[i]);
    } else {
      (void)proto::encode(m, 1, frames[i]);
    }
  }
  // SLCAN stream
  std::string stream;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char line[slcan::kMaxLine + 1];
    stream.append(line, slcan::format_frame(frames[i], line, sizeof line));
  }
  {
    slcan::SlcanLineAssembler a;
    std::size_t ok = 0;
    std::size_t done = 0;
    const auto t0 = SteadyClock::now();
    while (done < n) {
      for (char c : stream) {
        if (a.feed(c)) {
          CanFrame f;
          ok += slcan::parse_frame(a.line(), a.length(), f) == slcan::ParseResult::kOk ? 1 : 0;
          ++done;
        }
      }
    }
    report("slcan.parse", done, seconds_since(t0), ok);
  }
  {
    const std::string path = dir + "/can_host_bench.log";
    std::size_t written = 0;
    const auto t0 = SteadyClock::now();
    {
      canio::CandumpLogWriter w(path, "can0");
      for (std::size_t i = 0; i < n; ++i) w.write(frames[i % frames.size()], 1700000000000000ull + i * 100);
      w.flush();
      written = w.frames();
    }
    report("candump.write", n, seconds_since(t0), written);
    std::remove(path.c_str());
  }
  {
    const std::string path = dir + "/can_host_bench.pcap";
    std::size_t written = 0;
    const auto t0 = SteadyClock::now();
    {
      canio::PcapWriter w(path);
      for (std::size_t i = 0; i < n; ++i) w.write(frames[i % frames.size()], 1700000000000000ull + i * 100);
      w.flush();
      written = w.frames();
    }
    report("pcap.write", n, seconds_since(t0), written);
    std::remove(path.c_str());
  }
  {
    std::size_t ok = 0;
    proto::AnyMessage m{};
    const auto t0 = SteadyClock::now();
    for (std::size_t i = 0; i < n; ++i) ok += proto::decode_any(frames[i % frames.size()], 1, m) == proto::DecodeResult::kOk ? 1 : 0;
    report("codec.decode", n, seconds_since(t0), ok);
  }
  return 0;
}
