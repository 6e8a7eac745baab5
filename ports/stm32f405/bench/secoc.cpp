// QEMU instruction counts of authentication (firmware/secoc, mbedTLS 2.28.3 built for the board):
// AES-128-CMAC over 0, 16 and 32 bytes, the SecOC authenticator, and the verifier on an accepted
// frame of one and of two AES input blocks, a bad authenticator, and the refusals made before any
// AES work. Checks first (selfcheck): RFC 4493's four examples, a frame accepted, replayed,
// flipped; then the crypto memory: the smallest buffer one Cmac starts in, the allocations at boot,
// and none after boot (after_boot=0) across every verification below. QEMU instruction counts, not
// Cortex-M4 cycles (docs/performance.md, "Authentication").
#include <cstdint>

#include "bench.hpp"
#include "core/text_writer.hpp"
#include "secoc/authenticator.hpp"
#include "secoc/cmac.hpp"
#include "secoc/crypto_memory.hpp"
#include "secoc/rfc4493_vectors.hpp"

using namespace ftskill;
using namespace ftskill::secoc;

namespace {

volatile std::uint32_t g_sink = 0;
constexpr std::uint16_t kMotionId = 0x101;
constexpr std::uint16_t kLongId = 0x601;
constexpr VerifiedDataId kIds[] = {{kMotionId, kMotionCommandProfile}, {kLongId, Profile{48, 64}}};
constexpr std::uint32_t kFrames = 64;

struct Signed {
  std::uint64_t freshness_bits;
  Tag tag;
};
Signed g_signed[kFrames];
std::uint8_t g_probe[1024];

bool same(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

// The smallest crypto memory one Cmac::start() succeeds in (8-byte steps).
std::uint32_t minimum_crypto_memory() {
  for (std::size_t n = 64; n <= sizeof g_probe; n += 8) {
    start_crypto_memory(g_probe, n);
    Cmac probe;
    const bool ok = probe.start() == Status::kOk;
    probe.stop();
    if (ok) return static_cast<std::uint32_t>(n);
  }
  return 0;
}

void print_memory(std::uint32_t minimum) {
  const CryptoMemoryStatus m = crypto_memory_status();
  char buffer[200];
  TextWriter w(buffer, sizeof buffer);
  w.str("bench secoc.crypto_memory buffer=").u64(kCryptoMemoryBytes).str(" minimum_bytes=").u64(minimum)
      .str(" allocations=").u64(m.allocations).str(" bytes_served=").u64(m.bytes_served)
      .str(" releases=").u64(m.releases).str(" refused_full=").u64(m.refused_full)
      .str(" after_boot=").u64(m.after_boot).ch('\n');
  bench::print_line(w.c_str());
  TextWriter z(buffer, sizeof buffer);
  z.str("bench secoc.object_bytes cmac=").u64(sizeof(Cmac)).str(" verifier=").u64(sizeof(Verifier))
      .str(" authenticator=").u64(sizeof(Authenticator)).ch('\n');
  bench::print_line(z.c_str());
}

}  // namespace

void bench_run() {
  std::uint32_t failures = 0;
  const std::uint32_t minimum = minimum_crypto_memory();

  // Boot: the crypto memory, the contexts, the key; then nothing more may be allocated.
  start_crypto_memory();
  Cmac cmac;
  failures += cmac.start() == Status::kOk ? 0u : 1u;
  failures += cmac.set_key(rfc4493::kKey) == Status::kOk ? 0u : 1u;
  end_of_boot();

  for (const auto& example : rfc4493::kExamples) {
    std::uint8_t mac[kMacBytes] = {};
    failures += cmac.mac(rfc4493::kMessage, example.length, mac) == Status::kOk ? 0u : 1u;
    failures += same(mac, example.mac, kMacBytes) ? 0u : 1u;
  }

  constexpr std::uint32_t kN = 200;
  const std::size_t lengths[] = {0, 16, 32};
  const char* names[] = {"cmac.mac.0_bytes", "cmac.mac.16_bytes", "cmac.mac.32_bytes"};
  for (std::size_t k = 0; k < 3; ++k) {
    std::uint8_t mac[kMacBytes];
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      (void)cmac.mac(rfc4493::kMessage, lengths[k], mac);
      g_sink = g_sink + mac[0];
    }
    bench::report(names[k], m.instructions(), kN);
  }

  Authenticator authenticator(cmac);
  const std::uint8_t* payload = rfc4493::kMessage;  // 8 bytes (one input block) or 24 (two)
  {
    bench::Measure m;
    for (std::uint32_t i = 0; i < kN; ++i) {
      const Result<Tag> t = authenticator.authenticate(kMotionId, payload, 8, i + 1u, kMotionCommandProfile.mac_bits);
      g_sink = g_sink + t.value().bytes[0];
    }
    bench::report("secoc.authenticate.8_byte_payload", m.instructions(), kN);
  }

  // Accepted frames, one and two input blocks.
  const std::size_t payload_lengths[] = {8, 24};
  const std::uint16_t ids[] = {kMotionId, kLongId};
  const char* verify_names[] = {"secoc.verify.accepted.8_byte_payload", "secoc.verify.accepted.24_byte_payload"};
  for (std::size_t k = 0; k < 2; ++k) {
    Verifier verifier(cmac, kIds, 2);
    const Profile p = kIds[k].profile;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      const Result<Tag> t = authenticator.authenticate(ids[k], payload, payload_lengths[k], i + 1u, p.mac_bits);
      g_signed[i] = Signed{truncated_freshness(i + 1u, p.freshness_bits), t.value()};
    }
    std::uint32_t accepted = 0;
    bench::Measure m;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      verifier.start_period();
      const VerifyResult r = verifier.verify(ids[k], payload, payload_lengths[k], g_signed[i].freshness_bits,
                                             g_signed[i].tag.bytes, g_signed[i].tag.size());
      accepted += r.accepted() ? 1u : 0u;
    }
    bench::report(verify_names[k], m.instructions(), kFrames);
    failures += accepted == kFrames ? 0u : 1u;
  }

  {
    Verifier verifier(cmac, kIds, 2);
    const Result<Tag> t = authenticator.authenticate(kMotionId, payload, 8, 1, 32);
    Tag forged = t.value();
    forged.bytes[3] ^= 1u;
    VerifierSettings unthrottled;
    unthrottled.failure_burst = 255;
    Verifier flood(cmac, kIds, 2, unthrottled);
    std::uint32_t refused = 0;
    bench::Measure m;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      flood.start_period();
      refused += flood.verify(kMotionId, payload, 8, 1, forged.bytes, forged.size()).verdict == Verdict::kBadAuthenticator ? 1u : 0u;
    }
    bench::report("secoc.verify.bad_authenticator", m.instructions(), kFrames);
    failures += refused == kFrames ? 0u : 1u;

    failures += verifier.verify(kMotionId, payload, 8, 1, t.value().bytes, t.value().size()).accepted() ? 0u : 1u;
    std::uint32_t replayed = 0;
    bench::Measure r;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      replayed += verifier.verify(kMotionId, payload, 8, 1, t.value().bytes, t.value().size()).verdict == Verdict::kReplayed ? 1u : 0u;
    }
    bench::report("secoc.verify.replayed", r.instructions(), kFrames);
    failures += replayed == kFrames ? 0u : 1u;

    // The period's budget spent: the rest of a flood costs this much each.
    for (int i = 0; i < 8; ++i) (void)flood.verify(kMotionId, payload, 8, 1, forged.bytes, forged.size());
    std::uint32_t dropped = 0;
    bench::Measure o;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      dropped += flood.verify(kMotionId, payload, 8, 1, forged.bytes, forged.size()).verdict == Verdict::kOverBudget ? 1u : 0u;
    }
    bench::report("secoc.verify.over_budget", o.instructions(), kFrames);
    failures += dropped == kFrames ? 0u : 1u;
  }

  const CryptoMemoryStatus memory = crypto_memory_status();
  failures += memory.after_boot == 0 && memory.refused_full == 0 && memory.allocations == 2 ? 0u : 1u;
  print_memory(minimum);
  bench::print_line(failures == 0 ? "bench secoc.selfcheck failures=0\n" : "bench secoc.selfcheck failures=NONZERO\n");
}
