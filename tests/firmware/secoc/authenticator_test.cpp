// tests/firmware/secoc/authenticator_test.cpp — the authenticator and the verifier: the attacks
// this layer must refuse, each with the counter it moves and the state it leaves unchanged;
// freshness reconstruction across the wrap of the transmitted bits; the verification budget; the
// sender's freshness across a reset.
#include <cstdint>
#include <cstring>

#include "CppUTest/TestHarness.h"
#include "secoc/authenticator.hpp"
#include "secoc/crypto_memory.hpp"
#include "secoc/rfc4493_vectors.hpp"

using namespace ftskill;
using namespace ftskill::secoc;

namespace {

constexpr std::uint16_t kMotionId = 0x101;    // FT_MOTION of node 1
constexpr std::uint16_t kCommandId = 0x0A1;   // ROBOT_COMMAND of node 1
constexpr std::uint16_t kTransferId = 0x601;  // ROBOT_TRANSFER of node 1
constexpr std::uint16_t kNarrowId = 0x111;    // 8 freshness bits, to walk the wrap quickly
constexpr VerifiedDataId kIds[] = {
    {kMotionId, kMotionCommandProfile},
    {kCommandId, kMotionCommandProfile},
    {kTransferId, kTransferProfile},
    {kNarrowId, Profile{8, 32}},
};

struct Frame {
  std::uint16_t data_id;
  std::uint8_t payload[8];
  std::size_t length;
  std::uint64_t freshness_bits;  // what the frame carries
  Tag tag;
};

Profile profile_of(std::uint16_t data_id) {
  for (const auto& id : kIds) {
    if (id.data_id == data_id) return id.profile;
  }
  return Profile{48, 64};
}

}  // namespace

TEST_GROUP(Verifier) {
  Cmac cmac;
  Authenticator authenticator{cmac};
  Verifier verifier_object{cmac, kIds, sizeof kIds / sizeof kIds[0]};
  Verifier* verifier = &verifier_object;

  void setup() override {
    start_crypto_memory();
    CHECK(cmac.start() == Status::kOk);
    CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  }
  void teardown() override { cmac.stop(); }

  Frame sign(std::uint16_t data_id, std::uint64_t freshness, std::uint8_t first_byte = 0x05) {
    Frame f{};
    f.data_id = data_id;
    f.length = 8;
    for (std::size_t i = 0; i < 8; ++i) f.payload[i] = static_cast<std::uint8_t>(first_byte + 17 * i);
    const Profile p = profile_of(data_id);
    f.freshness_bits = truncated_freshness(freshness, p.freshness_bits);
    const Result<Tag> tag = authenticator.authenticate(data_id, f.payload, f.length, freshness, p.mac_bits);
    CHECK(tag.ok());
    f.tag = tag.value();
    return f;
  }
  VerifyResult receive(const Frame& f) {
    return verifier->verify(f.data_id, f.payload, f.length, f.freshness_bits, f.tag.bytes, f.tag.size());
  }
  // Verifications spread over periods, so the budget is never what refuses them.
  VerifyResult receive_in_new_period(const Frame& f) {
    verifier->start_period();
    return receive(f);
  }
};

TEST(Verifier, AcceptsFramesInOrderAndRemembersTheirFreshness) {
  for (std::uint64_t fv = 1; fv <= 5; ++fv) {
    const VerifyResult r = receive_in_new_period(sign(kMotionId, fv));
    CHECK(r.verdict == Verdict::kAccepted);
    CHECK_EQUAL(fv, r.freshness);
  }
  CHECK_EQUAL(5u, verifier->counters().accepted);
  CHECK_EQUAL(5u, verifier->last_freshness(kMotionId));
  CHECK_EQUAL(0u, verifier->counters().rejected());
}

TEST(Verifier, AcceptsAfterLostFramesWithinTheWindow) {
  CHECK(receive_in_new_period(sign(kMotionId, 1)).accepted());
  const VerifyResult r = receive_in_new_period(sign(kMotionId, 1000));
  CHECK(r.accepted());
  CHECK_EQUAL(1000u, verifier->last_freshness(kMotionId));
}

TEST(Verifier, RefusesAReplayedFrameAndCountsIt) {
  const Frame f = sign(kMotionId, 7);
  CHECK(receive_in_new_period(f).accepted());
  const std::uint32_t macs = verifier->counters().macs_computed;
  CHECK(receive_in_new_period(f).verdict == Verdict::kReplayed);
  CHECK_EQUAL(1u, verifier->counters().replayed);
  CHECK_EQUAL(macs, verifier->counters().macs_computed);  // refused before any AES work
  CHECK_EQUAL(7u, verifier->last_freshness(kMotionId));
}

TEST(Verifier, RefusesRolledBackFreshnessAsStale) {
  const Frame old_frame = sign(kMotionId, 10);
  CHECK(receive_in_new_period(old_frame).accepted());
  CHECK(receive_in_new_period(sign(kMotionId, 11)).accepted());
  CHECK(receive_in_new_period(sign(kMotionId, 12)).accepted());
  CHECK(receive_in_new_period(old_frame).verdict == Verdict::kStale);  // a recorded older frame
  CHECK(receive_in_new_period(sign(kMotionId, 9)).verdict == Verdict::kStale);  // correctly signed, but rolled back
  CHECK_EQUAL(2u, verifier->counters().stale);
  CHECK_EQUAL(12u, verifier->last_freshness(kMotionId));
  CHECK(receive_in_new_period(sign(kMotionId, 13)).accepted());
}

TEST(Verifier, RefusesEveryOneBitFlipInThePayload) {
  std::uint64_t fv = 1;
  CHECK(receive_in_new_period(sign(kMotionId, fv)).accepted());
  for (unsigned bit = 0; bit < 64; ++bit) {
    Frame f = sign(kMotionId, fv + 1);
    f.payload[bit / 8] = static_cast<std::uint8_t>(f.payload[bit / 8] ^ (1u << (bit % 8)));
    // A verifier in the same state for each, so the throttle is not what refuses them.
    Verifier v(cmac, kIds, sizeof kIds / sizeof kIds[0]);
    CHECK(v.restore(kMotionId, fv) == Status::kOk);
    v.start_period();
    CHECK(v.verify(f.data_id, f.payload, f.length, f.freshness_bits, f.tag.bytes, f.tag.size()).verdict ==
          Verdict::kBadAuthenticator);
    CHECK_EQUAL(1u, v.counters().bad_authenticator);
    CHECK_EQUAL(fv, v.last_freshness(kMotionId));
  }
  CHECK(receive_in_new_period(sign(kMotionId, fv + 1)).accepted());
}

TEST(Verifier, RefusesEveryOneBitFlipInTheAuthenticator) {
  // The 32-bit motion authenticator and the 64-bit transfer authenticator, every bit.
  const std::uint16_t ids[] = {kMotionId, kTransferId};
  for (std::uint16_t id : ids) {
    const Profile p = profile_of(id);
    for (unsigned bit = 0; bit < p.mac_bits; ++bit) {
      Frame f = sign(id, 2);
      f.tag.bytes[bit / 8] = static_cast<std::uint8_t>(f.tag.bytes[bit / 8] ^ (0x80u >> (bit % 8)));
      Verifier v(cmac, kIds, sizeof kIds / sizeof kIds[0]);
      CHECK(v.restore(id, 1) == Status::kOk);
      v.start_period();
      CHECK(v.verify(f.data_id, f.payload, f.length, f.freshness_bits, f.tag.bytes, f.tag.size()).verdict ==
            Verdict::kBadAuthenticator);
      CHECK_EQUAL(1u, v.counters().bad_authenticator);
      CHECK_EQUAL(1u, v.last_freshness(id));
    }
  }
}

TEST(Verifier, RefusesAFlippedFreshnessBit) {
  CHECK(receive_in_new_period(sign(kMotionId, 1)).accepted());
  Frame f = sign(kMotionId, 2);
  f.freshness_bits ^= 0x4;  // 6: fresh, but not what was signed
  CHECK(receive_in_new_period(f).verdict == Verdict::kBadAuthenticator);
  CHECK_EQUAL(1u, verifier->last_freshness(kMotionId));
}

TEST(Verifier, RefusesATruncatedAuthenticator) {
  const Frame f = sign(kMotionId, 1);
  for (std::size_t length = 0; length < f.tag.size(); ++length) {
    CHECK(verifier->verify(f.data_id, f.payload, f.length, f.freshness_bits, f.tag.bytes, length).verdict ==
          Verdict::kBadLength);
  }
  CHECK_EQUAL(f.tag.size(), verifier->counters().bad_length);
  CHECK_EQUAL(0u, verifier->counters().macs_computed);
  CHECK_EQUAL(0u, verifier->last_freshness(kMotionId));
  CHECK(receive(f).accepted());
}

TEST(Verifier, RefusesAFrameSignedForAnotherDataId) {
  Frame f = sign(kCommandId, 1);
  f.data_id = kMotionId;  // the same bytes on the other identifier (another node's, another message)
  CHECK(receive_in_new_period(f).verdict == Verdict::kBadAuthenticator);
  CHECK_EQUAL(0u, verifier->last_freshness(kMotionId));
  f.data_id = 0x102;  // a data id this verifier does not know
  CHECK(receive_in_new_period(f).verdict == Verdict::kUnknownDataId);
  CHECK_EQUAL(1u, verifier->counters().unknown_data_id);
}

TEST(Verifier, WithoutAKeyEveryFrameIsRefusedForThatReason) {
  const Frame good = sign(kMotionId, 1);
  cmac.clear_key();
  CHECK(receive_in_new_period(good).verdict == Verdict::kNoKey);
  Frame unknown = good;
  unknown.data_id = 0x7FF;
  CHECK(receive_in_new_period(unknown).verdict == Verdict::kNoKey);
  CHECK(verifier->verify(kMotionId, good.payload, good.length, good.freshness_bits, good.tag.bytes, 1).verdict ==
        Verdict::kNoKey);
  CHECK_EQUAL(3u, verifier->counters().no_key);
  CHECK_EQUAL(0u, verifier->counters().macs_computed);
  CHECK_EQUAL(0u, verifier->last_freshness(kMotionId));
  CHECK(authenticator.authenticate(kMotionId, good.payload, good.length, 1, 32).status() == Status::kRefused);
}

TEST(Verifier, ReconstructsFreshnessAcrossTheWrapOfTheTransmittedBits) {
  // 8 bits on the wire: 250, 255, 256 (carries 0), 300 (carries 44), ... across several wraps,
  // each step under the window of 127.
  CHECK(verifier->restore(kNarrowId, 249) == Status::kOk);
  const std::uint64_t values[] = {250, 255, 256, 300, 383, 510, 511, 512, 513, 640, 767, 768, 895};
  for (std::uint64_t fv : values) {
    const Frame f = sign(kNarrowId, fv);
    CHECK(f.freshness_bits < 256);
    const VerifyResult r = receive_in_new_period(f);
    CHECK(r.accepted());
    CHECK_EQUAL(fv, r.freshness);
  }
  // 24 bits: the motion profile across 2^24.
  CHECK(verifier->restore(kMotionId, (1u << 24) - 2) == Status::kOk);
  for (std::uint64_t fv = (1u << 24) - 1; fv <= (1u << 24) + 2; ++fv) {
    const VerifyResult r = receive_in_new_period(sign(kMotionId, fv));
    CHECK(r.accepted());
    CHECK_EQUAL(fv, r.freshness);
  }
}

TEST(Verifier, AFrameJustOutsideTheWindowIsStaleNotAccepted) {
  CHECK(verifier->restore(kNarrowId, 1000) == Status::kOk);
  // 128 ahead is half the 8-bit modulus: read as 128 behind, refused without AES work.
  CHECK(receive_in_new_period(sign(kNarrowId, 1128)).verdict == Verdict::kStale);
  CHECK(receive_in_new_period(sign(kNarrowId, 1127)).accepted());
}

TEST(Verifier, ImplicitFreshnessIsTheNextNumber) {
  CHECK(receive_in_new_period(sign(kTransferId, 1)).accepted());
  const Frame replay = sign(kTransferId, 1);
  CHECK(receive_in_new_period(replay).verdict == Verdict::kBadAuthenticator);  // expected 2 now
  CHECK(receive_in_new_period(sign(kTransferId, 3)).verdict == Verdict::kBadAuthenticator);
  CHECK(receive_in_new_period(sign(kTransferId, 2)).accepted());
  CHECK_EQUAL(2u, verifier->last_freshness(kTransferId));
}

TEST(Verifier, FreshnessBitsPastTheProfileAreRefused) {
  Frame f = sign(kNarrowId, 5);
  f.freshness_bits = 0x105;
  CHECK(receive_in_new_period(f).verdict == Verdict::kBadLength);
}

TEST(Verifier, TheLastFreshnessValueIsTheEnd) {
  CHECK(verifier->restore(kMotionId, kFreshnessMax - 1) == Status::kOk);
  CHECK(receive_in_new_period(sign(kMotionId, kFreshnessMax)).accepted());
  Frame f = sign(kMotionId, kFreshnessMax);
  f.freshness_bits = truncated_freshness(kFreshnessMax + 1, 24);
  CHECK(receive_in_new_period(f).verdict == Verdict::kFreshnessExhausted);
  CHECK(verifier->restore(kMotionId, kFreshnessMax + 1) == Status::kInvalidArgument);
}

TEST(Verifier, AFloodOverTheBudgetIsDroppedAndTheNextPeriodAcceptsTheLegitimateFrame) {
  VerifierSettings settings;
  settings.verifications_per_period = 4;
  settings.failure_burst = 255;  // the budget alone is tested here
  Verifier v(cmac, kIds, sizeof kIds / sizeof kIds[0], settings);
  v.start_period();
  Frame forged = sign(kCommandId, 1);
  forged.tag.bytes[0] ^= 1u;
  for (int i = 0; i < 1000; ++i) {
    (void)v.verify(forged.data_id, forged.payload, forged.length, forged.freshness_bits, forged.tag.bytes, forged.tag.size());
  }
  CHECK_EQUAL(4u, v.counters().macs_computed);  // bounded work: the period's budget
  CHECK_EQUAL(4u, v.counters().bad_authenticator);
  CHECK_EQUAL(996u, v.counters().over_budget);
  const Frame legit = sign(kCommandId, 1);
  CHECK(v.verify(legit.data_id, legit.payload, legit.length, legit.freshness_bits, legit.tag.bytes, legit.tag.size()).verdict ==
        Verdict::kOverBudget);
  v.start_period();
  CHECK(v.verify(legit.data_id, legit.payload, legit.length, legit.freshness_bits, legit.tag.bytes, legit.tag.size()).accepted());
  CHECK_EQUAL(1u, v.counters().accepted);
}

TEST(Verifier, BadAuthenticatorsBeyondTheAllowanceAreThrottledUntilItRefills) {
  VerifierSettings settings;
  settings.verifications_per_period = 4;
  settings.failure_burst = 4;
  settings.failure_refill_periods = 1000;
  Verifier v(cmac, kIds, sizeof kIds / sizeof kIds[0], settings);
  Frame forged = sign(kCommandId, 1);
  forged.tag.bytes[3] ^= 0x10u;
  // One forged frame every period for ten seconds of periods.
  for (int period = 0; period < 10000; ++period) {
    v.start_period();
    (void)v.verify(forged.data_id, forged.payload, forged.length, forged.freshness_bits, forged.tag.bytes, forged.tag.size());
  }
  // 4 at once, then one a second: 4 + 9 guesses, not 10,000.
  CHECK_EQUAL(13u, v.counters().bad_authenticator);
  CHECK_EQUAL(13u, v.counters().macs_computed);
  CHECK_EQUAL(10000u - 13u, v.counters().throttled);
  // Another data id is not throttled by it.
  const Frame motion = sign(kMotionId, 1);
  CHECK(v.verify(motion.data_id, motion.payload, motion.length, motion.freshness_bits, motion.tag.bytes, motion.tag.size()).accepted());
  // The attacked data id accepts the legitimate frame once its allowance refills.
  const Frame legit = sign(kCommandId, 1);
  for (int period = 0; period < 1000; ++period) v.start_period();
  CHECK(v.verify(legit.data_id, legit.payload, legit.length, legit.freshness_bits, legit.tag.bytes, legit.tag.size()).accepted());
}

TEST(Verifier, RefusalsBeforeTheMacCostNoBudget) {
  VerifierSettings settings;
  settings.verifications_per_period = 1;
  Verifier v(cmac, kIds, sizeof kIds / sizeof kIds[0], settings);
  v.start_period();
  const Frame f = sign(kMotionId, 1);
  CHECK(v.verify(f.data_id, f.payload, f.length, f.freshness_bits, f.tag.bytes, f.tag.size()).accepted());
  for (int i = 0; i < 100; ++i) {
    CHECK(v.verify(f.data_id, f.payload, f.length, f.freshness_bits, f.tag.bytes, f.tag.size()).verdict == Verdict::kReplayed);
  }
  CHECK_EQUAL(1u, v.counters().macs_computed);
  CHECK_EQUAL(100u, v.counters().replayed);
}

TEST_GROUP(FreshnessCounter) {};

TEST(FreshnessCounter, UsesNothingBeforeTheFirstReservationIsPersisted) {
  FreshnessCounter c(1000);
  c.start(0);
  CHECK(c.next().status() == Status::kRefused);
  CHECK_EQUAL(1000u, c.ceiling_to_persist());
  c.reserved(1000);
  CHECK_EQUAL(1u, c.next().value());
  CHECK_EQUAL(0u, c.ceiling_to_persist());
}

TEST(FreshnessCounter, AsksForTheNextReservationAtHalfAndNeverWaitsIfItIsKept) {
  FreshnessCounter c(1000);
  c.start(0);
  c.reserved(c.ceiling_to_persist());
  for (std::uint64_t expected = 1; expected <= 5000; ++expected) {
    const std::uint64_t ceiling = c.ceiling_to_persist();
    if (ceiling != 0) c.reserved(ceiling);
    const Result<std::uint64_t> v = c.next();
    CHECK(v.ok());
    CHECK_EQUAL(expected, v.value());
  }
}

TEST(FreshnessCounter, AfterAResetContinuesAbovePersistedCeilingWithinTheReceiversWindow) {
  constexpr std::uint64_t kStep = std::uint64_t{1} << 22;
  FreshnessCounter before(kStep);
  before.start(0);
  std::uint64_t persisted = 0;
  std::uint64_t used = 0;
  for (int i = 0; i < 3'000'000; ++i) {
    const std::uint64_t ceiling = before.ceiling_to_persist();
    if (ceiling != 0) {
      persisted = ceiling;
      before.reserved(ceiling);
    }
    used = before.next().value();
  }
  FreshnessCounter after(kStep);  // the reset: only `persisted` survives
  after.start(persisted);
  after.reserved(after.ceiling_to_persist());
  const std::uint64_t first = after.next().value();
  CHECK(first > used);                                   // never a value used before the reset
  CHECK(first - used < (std::uint64_t{1} << 23));        // and inside a 24-bit receiver's window
}
