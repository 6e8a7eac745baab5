// tests/firmware/secoc/authenticator_frames_main.cpp — prints the authenticator of a few frames,
// one a line, for the independent cross-check (authenticator_crosscheck.py):
//   KEY <hex>
//   FRAME <data id hex> <payload hex or -> <freshness decimal> <mac bits> <freshness bits on the wire hex> <tag hex>
#include <cstdint>
#include <cstdio>

#include "secoc/authenticator.hpp"
#include "secoc/crypto_memory.hpp"

using namespace ftskill;
using namespace ftskill::secoc;

namespace {
void hex(const std::uint8_t* bytes, std::size_t n) {
  if (n == 0) std::printf("-");
  for (std::size_t i = 0; i < n; ++i) std::printf("%02x", bytes[i]);
}
}  // namespace

int main() {
  // A key that is not RFC 4493's, so the check covers more than the catalogue.
  const std::uint8_t key[kKeyBytes] = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77,
                                       0x88, 0x99, 0xaa, 0xbb, 0xcc, 0xdd, 0xee, 0xff};
  start_crypto_memory();
  Cmac cmac;
  if (cmac.start() != Status::kOk || cmac.set_key(key) != Status::kOk) return 1;
  Authenticator authenticator(cmac);
  struct Case {
    std::uint16_t data_id;
    std::uint8_t length;
    std::uint64_t freshness;
    Profile profile;
  };
  const Case cases[] = {
      {0x101, 8, 1, kMotionCommandProfile},             // FT_MOTION-sized, first frame
      {0x101, 8, 0x00FFFFFF, kMotionCommandProfile},    // the 24 wire bits about to wrap
      {0x101, 8, 0x01000000, kMotionCommandProfile},    // and wrapped
      {0x0A1, 6, 42, kMotionCommandProfile},            // a shorter payload
      {0x601, 24, 7, kTransferProfile},                 // two input blocks, 64-bit tag, implicit freshness
      {0x601, 0, kFreshnessMax, kTransferProfile},      // empty payload, the last freshness value
      {0x7FF, 16, 0x123456789ABCull, Profile{48, 128}}, // the whole MAC
  };
  std::printf("KEY ");
  hex(key, sizeof key);
  std::printf("\n");
  for (const Case& c : cases) {
    std::uint8_t payload[kMaxPayloadBytes];
    for (std::size_t i = 0; i < c.length; ++i) payload[i] = static_cast<std::uint8_t>(0x30 + 7 * i + c.data_id);
    const Result<Tag> tag = authenticator.authenticate(c.data_id, payload, c.length, c.freshness, c.profile.mac_bits);
    if (!tag.ok()) return 1;
    std::printf("FRAME %04x ", c.data_id);
    hex(payload, c.length);
    std::printf(" %llu %u %llx ", static_cast<unsigned long long>(c.freshness), c.profile.mac_bits,
                static_cast<unsigned long long>(truncated_freshness(c.freshness, c.profile.freshness_bits)));
    hex(tag.value().bytes, tag.value().size());
    std::printf("\n");
  }
  cmac.stop();
  return 0;
}
