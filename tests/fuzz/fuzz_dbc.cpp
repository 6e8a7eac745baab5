// tests/fuzz/fuzz_dbc.cpp — libFuzzer target: the DBC reader on arbitrary text, then every
// signal of whatever it kept decoded from an all-ones and an all-zeros frame of the message's
// length (and the multiplexing asked who is present), and the messages used as a bus DBC for
// frames cut from the same input. Needs: ftskill_capture. Invariants: the reader never throws
// for content (defects are warnings); a kept signal never reads outside its message; the bus
// never counts more decoded frames than it was given.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "capture/bus_traffic.hpp"
#include "capture/dbc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill::capture;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const Dbc db = parse_dbc(text, "fuzz.dbc");
  std::uint8_t ones[64], zeros[64] = {};
  for (auto& b : ones) b = 0xFF;
  for (const auto& m : db.messages) {
    if (db.find(m.id, m.extended) == nullptr) std::abort();
    const std::size_t len = m.length == 0 ? 64 : m.length;
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const auto& s = m.signals[i];
      if (!s.fits(len)) std::abort();
      (void)s.decode(ones, len);
      (void)s.decode(zeros, len);
      (void)m.present(i, ones, len);
      (void)m.present(i, zeros, len);
    }
  }
  const Dbc protocol;
  BusTraffic bus(protocol, 1);
  bus.add_dbc(db);
  std::uint64_t given = 0;
  for (const auto& m : db.messages) {  // one frame per message, its bytes from the input
    CaptureFrame f;
    f.id = m.id;
    f.extended = m.extended;
    f.len = static_cast<std::uint8_t>(m.length);
    for (std::size_t k = 0; k < f.len; ++k) f.data[k] = data[(k * 7 + m.id) % (size ? size : 1)];
    if (size > 0) (void)bus.on_foreign_frame(f);
    ++given;
  }
  if (bus.frames() > given) std::abort();
  return 0;
}
