// Fuzz target: the SLCAN line assembler and parser (drivers/slcan/slcan_codec.hpp) and the adapter's
// command handling (SlcanAdapter) on arbitrary serial input.
// Properties: never crashes; every line that parses as a frame formats back into a line that
// parses to the same frame; the adapter answers within its bounded buffers.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "doubles/can_bus_spy.hpp"
#include "doubles/fake_clock.hpp"
#include "slcan/slcan.hpp"

namespace {
class BytesPort final : public ftskill::SerialPort {
 public:
  BytesPort(const std::uint8_t* d, std::size_t n) : data_(d), size_(n) {}
  std::size_t write(const std::uint8_t*, std::size_t len) override { return len; }
  std::size_t read(std::uint8_t* out, std::size_t max) override {
    const std::size_t n = size_ - pos_ < max ? size_ - pos_ : max;
    if (n > 0) std::memcpy(out, data_ + pos_, n);
    pos_ += n;
    return n;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill;
  slcan::SlcanLineAssembler lines;
  for (std::size_t i = 0; i < size; ++i) {
    if (!lines.feed(static_cast<char>(data[i])) || lines.error_reply()) continue;
    CanFrame f;
    std::int32_t ts = -1;
    if (slcan::parse_frame(lines.line(), lines.length(), f, &ts) != slcan::ParseResult::kOk) continue;
    char out[slcan::kMaxLine + 1];
    const std::size_t n = slcan::format_frame(f, out, sizeof out, ts);
    if (n < 2 || out[n - 1] != slcan::kCr) std::abort();
    CanFrame back;
    if (slcan::parse_frame(out, n - 1, back) != slcan::ParseResult::kOk || !(back == f)) std::abort();
  }
  test::FakeClock clock;
  test::CanBusSpy bus;
  BytesPort port(data, size);
  slcan::SlcanAdapter adapter(port, bus);
  for (std::size_t i = 0; i <= size / 64 + 1; ++i) adapter.poll();
  slcan::SlcanBus host(port, clock);
  CanRxFrame rx;
  while (host.receive(rx)) {
    if (!rx.frame.valid()) std::abort();
  }
  return 0;
}
