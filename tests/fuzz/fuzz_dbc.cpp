// tests/fuzz/fuzz_dbc.cpp — libFuzzer target: the DBC reader on arbitrary text, then every
// signal of whatever it accepted decoded from an all-ones and an all-zeros frame of the
// message's length. Needs: ftskill_capture. Invariants: bad text ends in DbcError (never a crash);
// an accepted signal never reads outside its message.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "capture/dbc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill::capture;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Dbc db;
  try {
    db = parse_dbc(text, "fuzz.dbc");
  } catch (const DbcError&) {
    return 0;
  }
  std::uint8_t ones[64], zeros[64] = {};
  for (auto& b : ones) b = 0xFF;
  for (const auto& m : db.messages) {
    if (db.find(m.id, m.extended) == nullptr) std::abort();
    for (const auto& s : m.signals) {
      if (!s.fits(m.length == 0 ? 64 : m.length)) std::abort();
      (void)s.decode(ones, m.length == 0 ? 64 : m.length);
      (void)s.decode(zeros, m.length == 0 ? 64 : m.length);
    }
  }
  return 0;
}
