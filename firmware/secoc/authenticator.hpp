// firmware/secoc/authenticator.hpp — the SecOC authenticator (AUTOSAR SecOC style) and its
// verifier: truncated AES-128-CMAC over (data id, payload, freshness), per-data-id freshness,
// replay and stale freshness refused, each rejection counted, verification work bounded.
//
// What is authenticated (docs/security.md, "Authenticator and freshness"; an independent Python
// implementation from that page alone is tests/firmware/secoc/authenticator_crosscheck.py):
//
//   MAC input  = data id (16 bit, big-endian) | payload bytes | freshness (48 bit, big-endian)
//   authenticator = the first mac_bits bits of AES-128-CMAC(key, MAC input)
//
// Byte order is AUTOSAR's (network order), not the little-endian of the CAN signals: the MAC input
// is a cryptographic definition, never a frame. The freshness is a 48-bit monotonic counter per
// data id and sender (kFreshnessMax); a frame carries its low `freshness_bits` bits (a Profile),
// and the receiver reconstructs the full value from the last one it accepted:
//
//   freshness_bits == 0   implicit: the full value is last + 1 (a strict sequence, used where
//                         both ends count, e.g. one authenticated image transfer after another)
//   0 < bits < 48         delta = (received - last) mod 2^bits
//                           delta == 0              -> kReplayed (the last accepted frame again)
//                           delta >= 2^(bits - 1)   -> kStale (behind the last one: rolled back)
//                           else                    -> full value = last + delta (frames lost
//                                                      in between are fine: up to 2^(bits-1) - 1)
//   bits == 48            the full value itself: == last -> kReplayed, < last -> kStale
//
// A payload of up to 8 bytes (a classic CAN frame) with the 2-byte data id and the 6-byte
// freshness is exactly one AES block: 16 bytes.
//
// Verification work is bounded twice (so a flood costs bounded CPU and no stop waits behind it;
// stops are never authenticated, docs/security.md):
//   - per control period, at most VerifierSettings::verifications_per_period MAC computations,
//     all data ids together; a frame beyond them is dropped unverified (kOverBudget), never
//     queued: the caller calls start_period() once a period;
//   - per data id, at most `failure_burst` bad authenticators, refilled by one every
//     `failure_refill_periods`; while a data id has none left its frames are dropped unverified
//     (kThrottled). This bounds an attacker's guesses a year, the figure the tag lengths are
//     chosen for.
// Replayed, stale, too-long and unknown frames are refused before any AES work (O(1) each).
//
// No key (Cmac::has_key() false): every verify returns kNoKey, first, whatever the frame.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/status.hpp"
#include "secoc/cmac.hpp"

namespace ftskill::secoc {

inline constexpr std::size_t kFreshnessBytes = 6;  // 48 bits in the MAC input
inline constexpr std::uint64_t kFreshnessMax = (std::uint64_t{1} << 48) - 1u;
inline constexpr std::size_t kMaxPayloadBytes = 64;  // the longest authentic part this layer takes
inline constexpr std::size_t kMaxTagBytes = kMacBytes;

// How a frame class is authenticated: the freshness bits it carries (0, 4..47 or 48) and the MAC
// bits (1..128; the protocol uses multiples of 8).
struct Profile {
  std::uint8_t freshness_bits;
  std::uint8_t mac_bits;
};
constexpr bool valid(Profile p) {
  return (p.freshness_bits == 0 || (p.freshness_bits >= 4 && p.freshness_bits <= 48)) && p.mac_bits >= 1 &&
         p.mac_bits <= 128;
}
// The classes docs/security.md proposes for classic CAN (8-byte frames):
// motion and commands: an authenticator frame of link (8 bits) + freshness 24 + MAC 32;
inline constexpr Profile kMotionCommandProfile{24, 32};
// transfers: an authenticator frame of MAC 64 bits, freshness implicit (the next transfer number).
inline constexpr Profile kTransferProfile{0, 64};

struct Tag {
  std::uint8_t bytes[kMaxTagBytes] = {};
  std::uint8_t bits = 0;
  std::size_t size() const { return tag_bytes(bits); }
};

// The 16 + n MAC input bytes' first and last parts: data id and freshness, big-endian.
void put_data_id(std::uint16_t data_id, std::uint8_t (&out)[2]);
void put_freshness(std::uint64_t freshness, std::uint8_t (&out)[kFreshnessBytes]);
// The low `bits` bits of a freshness value (what the frame carries). bits 0..48.
constexpr std::uint64_t truncated_freshness(std::uint64_t freshness, std::uint8_t bits) {
  return bits >= 48 ? freshness & kFreshnessMax : freshness & ((std::uint64_t{1} << bits) - 1u);
}

// The sender's side. Cost: one Cmac::mac over 8 + n bytes (2 AES blocks for n <= 8, see cmac.hpp).
class Authenticator {
 public:
  explicit Authenticator(Cmac& cmac) : cmac_(cmac) {}
  // The authenticator of one frame. kRefused without a key; kInvalidArgument for a payload over
  // kMaxPayloadBytes, a freshness over kFreshnessMax or mac_bits outside 1..128; kIoError if
  // mbedTLS fails.
  [[nodiscard]] Result<Tag> authenticate(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length,
                                         std::uint64_t freshness, std::uint8_t mac_bits);

 private:
  Cmac& cmac_;
};

enum class Verdict : std::uint8_t {
  kAccepted = 0,
  kNoKey,              // no key provisioned: nothing is verified
  kUnknownDataId,      // not a data id this verifier was configured with
  kBadLength,          // payload over kMaxPayloadBytes, a tag not of the profile's length (a
                       // truncated authenticator), or freshness bits past the profile's width
  kReplayed,           // the freshness of the last accepted frame
  kStale,              // freshness behind the last accepted one (rolled back)
  kFreshnessExhausted, // the value would pass kFreshnessMax (the key must be changed first)
  kOverBudget,         // this period's verifications are spent: dropped unverified
  kThrottled,          // this data id's bad-authenticator allowance is spent: dropped unverified
  kBadAuthenticator,   // the MAC does not match
  kCryptoError,        // mbedTLS failed (not seen after a successful boot)
};
const char* to_string(Verdict v);

struct VerifierCounters {
  std::uint32_t accepted = 0;
  std::uint32_t no_key = 0;
  std::uint32_t unknown_data_id = 0;
  std::uint32_t bad_length = 0;
  std::uint32_t replayed = 0;
  std::uint32_t stale = 0;
  std::uint32_t freshness_exhausted = 0;
  std::uint32_t over_budget = 0;
  std::uint32_t throttled = 0;
  std::uint32_t bad_authenticator = 0;
  std::uint32_t crypto_error = 0;
  std::uint32_t macs_computed = 0;  // AES-CMAC computations (the bounded work)
  std::uint32_t rejected() const {
    return no_key + unknown_data_id + bad_length + replayed + stale + freshness_exhausted + over_budget + throttled +
           bad_authenticator + crypto_error;
  }
};

struct VerifyResult {
  Verdict verdict = Verdict::kNoKey;
  std::uint64_t freshness = 0;  // the reconstructed full value (kAccepted: now the last accepted)
  bool accepted() const { return verdict == Verdict::kAccepted; }
};

struct VerifiedDataId {
  std::uint16_t data_id;
  Profile profile;
};

struct VerifierSettings {
  std::uint8_t verifications_per_period = 4;     // MAC computations a control period (1 ms)
  std::uint8_t failure_burst = 4;                // bad authenticators a data id may take at once
  std::uint16_t failure_refill_periods = 1000;   // one more every this many periods (1 s at 1 kHz)
};

inline constexpr std::size_t kMaxVerifiedDataIds = 16;

class Verifier {
 public:
  // `ids`: 1..kMaxVerifiedDataIds entries, distinct data ids, valid profiles (contract); copied.
  // Freshness starts at 0 for every data id (the first frame a sender authenticates carries 1),
  // or where restore() puts it.
  Verifier(Cmac& cmac, const VerifiedDataId* ids, std::size_t count, VerifierSettings settings = {});

  // One received frame's authentic part, the freshness bits it carried (the low bits of the
  // sender's value, per the data id's profile; ignored for an implicit-freshness profile), and
  // its authenticator. State changes only on kAccepted (the data id's last freshness) and on
  // kBadAuthenticator (one failure allowance spent); every verdict moves its counter.
  // Cost: O(ids) to find the data id, then O(1) for every refusal before the MAC, and one
  // Cmac::mac over 8 + length bytes for a frame that reaches it (see cmac.hpp). QEMU instructions
  // (board.bench.secoc): 3,300 accepted with an 8-byte payload (one AES input block), 4,330 with
  // 24 bytes (two), 3,310 for a bad authenticator, 135 for a replay, 160 dropped over budget.
  // Stack: about 350 B with the MAC (the compiler's stack usage). No allocation.
  VerifyResult verify(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length,
                      std::uint64_t received_freshness, const std::uint8_t* tag, std::size_t tag_length);

  // Once per control period, before that period's verify() calls: renews the period's budget.
  void start_period();

  // The last accepted freshness of a data id (kUnknownDataId-safe: 0 for an unknown one), and
  // its restoration after a reset (from what the protocol layer persisted). restore() returns
  // kInvalidArgument for an unknown data id or a value over kFreshnessMax.
  std::uint64_t last_freshness(std::uint16_t data_id) const;
  [[nodiscard]] Status restore(std::uint16_t data_id, std::uint64_t last);

  const VerifierCounters& counters() const { return counters_; }
  std::uint8_t verifications_left() const { return static_cast<std::uint8_t>(settings_.verifications_per_period - used_); }

 private:
  struct Entry {
    VerifiedDataId id;
    std::uint64_t last;
    std::uint32_t refill_period;  // the period the failure allowance was last topped up
    std::uint8_t failures_left;
  };
  Entry* find(std::uint16_t data_id);
  const Entry* find(std::uint16_t data_id) const;
  Verdict reconstruct(const Entry& e, std::uint64_t received, std::uint64_t& full) const;
  void refill(Entry& e);
  VerifyResult count(Verdict v, std::uint64_t freshness);

  Cmac& cmac_;
  VerifierSettings settings_;
  Entry entries_[kMaxVerifiedDataIds] = {};
  std::size_t count_ = 0;
  std::uint32_t period_ = 0;
  std::uint8_t used_ = 0;
  VerifierCounters counters_;
};

// The sender's freshness across resets (docs/security.md, "Freshness across a reset"): a value is
// used only below a ceiling that was persisted first. At boot the sender continues from the
// persisted ceiling (every value the last run could have used is at or below it), and reserves
// `step` more before its first frame; it asks for the next reservation when half of the current
// one is used, so it never has to wait for the flash while it sends.
class FreshnessCounter {
 public:
  // step: 1..2^40 (contract). With 24 freshness bits on the wire, step <= 2^22 keeps the jump a
  // reset makes inside the receiver's window of 2^23 - 1.
  explicit FreshnessCounter(std::uint64_t step);
  // At boot: `persisted_ceiling` is the value the last run persisted (0 on a fresh board).
  void start(std::uint64_t persisted_ceiling);
  // The next value, or kRefused when the reservation is used up (the new ceiling is not persisted
  // yet), kFull at kFreshnessMax.
  [[nodiscard]] Result<std::uint64_t> next();
  // The ceiling to persist (and then report with reserved()), or 0 when none is needed.
  std::uint64_t ceiling_to_persist() const;
  void reserved(std::uint64_t persisted_ceiling);
  std::uint64_t last() const { return last_; }

 private:
  std::uint64_t step_;
  std::uint64_t last_ = 0;
  std::uint64_t ceiling_ = 0;  // persisted: values up to it may be used
};

}  // namespace ftskill::secoc
