// firmware/secoc/authenticator.cpp — see authenticator.hpp.
#include "secoc/authenticator.hpp"

#include "core/contract.hpp"

namespace ftskill::secoc {

void put_data_id(std::uint16_t data_id, std::uint8_t (&out)[2]) {
  out[0] = static_cast<std::uint8_t>(data_id >> 8);
  out[1] = static_cast<std::uint8_t>(data_id);
}

void put_freshness(std::uint64_t freshness, std::uint8_t (&out)[kFreshnessBytes]) {
  for (std::size_t i = 0; i < kFreshnessBytes; ++i) {
    out[i] = static_cast<std::uint8_t>(freshness >> (8u * (kFreshnessBytes - 1u - i)));
  }
}

Result<Tag> Authenticator::authenticate(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length,
                                        std::uint64_t freshness, std::uint8_t mac_bits) {
  if (length > kMaxPayloadBytes || (payload == nullptr && length > 0) || freshness > kFreshnessMax ||
      mac_bits < 1 || mac_bits > 128) {
    return Status::kInvalidArgument;
  }
  std::uint8_t id[2];
  std::uint8_t fv[kFreshnessBytes];
  put_data_id(data_id, id);
  put_freshness(freshness, fv);
  std::uint8_t full[kMacBytes];
  const Status s = cmac_.mac(id, sizeof id, payload, length, fv, sizeof fv, full);
  if (s != Status::kOk) return s;
  Tag tag;
  tag.bits = mac_bits;
  truncate_mac(full, mac_bits, tag.bytes);
  return tag;
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kAccepted: return "accepted";
    case Verdict::kNoKey: return "no key";
    case Verdict::kUnknownDataId: return "unknown data id";
    case Verdict::kBadLength: return "bad length";
    case Verdict::kReplayed: return "replayed";
    case Verdict::kStale: return "stale freshness";
    case Verdict::kFreshnessExhausted: return "freshness exhausted";
    case Verdict::kOverBudget: return "over budget";
    case Verdict::kThrottled: return "throttled";
    case Verdict::kBadAuthenticator: return "bad authenticator";
    case Verdict::kCryptoError: return "crypto error";
  }
  return "unknown";
}

Verifier::Verifier(Cmac& cmac, const VerifiedDataId* ids, std::size_t count, VerifierSettings settings)
    : cmac_(cmac), settings_(settings) {
  FTSKILL_EXPECT(ids != nullptr && count >= 1 && count <= kMaxVerifiedDataIds);
  FTSKILL_EXPECT(settings.verifications_per_period >= 1 && settings.failure_burst >= 1 &&
                 settings.failure_refill_periods >= 1);
  for (std::size_t i = 0; i < count; ++i) {
    FTSKILL_EXPECT(valid(ids[i].profile));
    for (std::size_t j = 0; j < i; ++j) FTSKILL_EXPECT(ids[j].data_id != ids[i].data_id);
    entries_[i] = Entry{ids[i], 0, 0, settings.failure_burst};
  }
  count_ = count;
}

Verifier::Entry* Verifier::find(std::uint16_t data_id) {
  return const_cast<Entry*>(static_cast<const Verifier*>(this)->find(data_id));
}

const Verifier::Entry* Verifier::find(std::uint16_t data_id) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (entries_[i].id.data_id == data_id) return &entries_[i];
  }
  return nullptr;
}

void Verifier::start_period() {
  ++period_;
  used_ = 0;
}

void Verifier::refill(Entry& e) {
  const std::uint32_t elapsed = period_ - e.refill_period;
  const std::uint32_t earned = elapsed / settings_.failure_refill_periods;
  if (earned == 0) return;
  const std::uint32_t topped = e.failures_left + earned;
  e.failures_left = static_cast<std::uint8_t>(topped > settings_.failure_burst ? settings_.failure_burst : topped);
  e.refill_period += earned * settings_.failure_refill_periods;
}

Verdict Verifier::reconstruct(const Entry& e, std::uint64_t received, std::uint64_t& full) const {
  const std::uint8_t bits = e.id.profile.freshness_bits;
  if (bits == 0) {
    if (e.last >= kFreshnessMax) return Verdict::kFreshnessExhausted;
    full = e.last + 1u;
    return Verdict::kAccepted;
  }
  if (bits >= 48) {
    if (received == e.last) return Verdict::kReplayed;
    if (received < e.last) return Verdict::kStale;
    full = received;
    return Verdict::kAccepted;
  }
  const std::uint64_t modulus = std::uint64_t{1} << bits;
  const std::uint64_t delta = (received - e.last) & (modulus - 1u);
  if (delta == 0) return Verdict::kReplayed;
  if (delta >= modulus / 2u) return Verdict::kStale;
  if (delta > kFreshnessMax - e.last) return Verdict::kFreshnessExhausted;
  full = e.last + delta;
  return Verdict::kAccepted;
}

VerifyResult Verifier::count(Verdict v, std::uint64_t freshness) {
  switch (v) {
    case Verdict::kAccepted: ++counters_.accepted; break;
    case Verdict::kNoKey: ++counters_.no_key; break;
    case Verdict::kUnknownDataId: ++counters_.unknown_data_id; break;
    case Verdict::kBadLength: ++counters_.bad_length; break;
    case Verdict::kReplayed: ++counters_.replayed; break;
    case Verdict::kStale: ++counters_.stale; break;
    case Verdict::kFreshnessExhausted: ++counters_.freshness_exhausted; break;
    case Verdict::kOverBudget: ++counters_.over_budget; break;
    case Verdict::kThrottled: ++counters_.throttled; break;
    case Verdict::kBadAuthenticator: ++counters_.bad_authenticator; break;
    case Verdict::kCryptoError: ++counters_.crypto_error; break;
  }
  return VerifyResult{v, freshness};
}

VerifyResult Verifier::verify(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length,
                              std::uint64_t received_freshness, const std::uint8_t* tag, std::size_t tag_length) {
  if (!cmac_.has_key()) return count(Verdict::kNoKey, 0);
  Entry* e = find(data_id);
  if (e == nullptr) return count(Verdict::kUnknownDataId, 0);
  const Profile p = e->id.profile;
  if (length > kMaxPayloadBytes || (payload == nullptr && length > 0) || tag == nullptr ||
      tag_length != tag_bytes(p.mac_bits) ||
      (p.freshness_bits > 0 && truncated_freshness(received_freshness, p.freshness_bits) != received_freshness)) {
    return count(Verdict::kBadLength, 0);
  }
  std::uint64_t full = 0;
  const Verdict fresh = reconstruct(*e, received_freshness, full);
  if (fresh != Verdict::kAccepted) return count(fresh, 0);
  refill(*e);
  if (e->failures_left == 0) return count(Verdict::kThrottled, full);
  if (used_ >= settings_.verifications_per_period) return count(Verdict::kOverBudget, full);
  ++used_;
  ++counters_.macs_computed;

  std::uint8_t id[2];
  std::uint8_t fv[kFreshnessBytes];
  put_data_id(data_id, id);
  put_freshness(full, fv);
  std::uint8_t mac[kMacBytes];
  if (cmac_.mac(id, sizeof id, payload, length, fv, sizeof fv, mac) != Status::kOk) {
    return count(Verdict::kCryptoError, full);
  }
  if (!tags_equal(mac, tag, p.mac_bits)) {
    if (e->failures_left == settings_.failure_burst) e->refill_period = period_;  // the refill clock starts now
    --e->failures_left;
    return count(Verdict::kBadAuthenticator, full);
  }
  e->last = full;
  return count(Verdict::kAccepted, full);
}

std::uint64_t Verifier::last_freshness(std::uint16_t data_id) const {
  const Entry* e = find(data_id);
  return e == nullptr ? 0 : e->last;
}

Status Verifier::restore(std::uint16_t data_id, std::uint64_t last) {
  Entry* e = find(data_id);
  if (e == nullptr || last > kFreshnessMax) return Status::kInvalidArgument;
  e->last = last;
  return Status::kOk;
}

FreshnessCounter::FreshnessCounter(std::uint64_t step) : step_(step) {
  FTSKILL_EXPECT(step >= 1 && step <= (std::uint64_t{1} << 40));
}

void FreshnessCounter::start(std::uint64_t persisted_ceiling) {
  // Every value the last run used is at or below its persisted ceiling: continue above it, and
  // use nothing before the next ceiling is persisted.
  last_ = persisted_ceiling > kFreshnessMax ? kFreshnessMax : persisted_ceiling;
  ceiling_ = last_;
}

Result<std::uint64_t> FreshnessCounter::next() {
  if (last_ >= kFreshnessMax) return Status::kFull;
  if (last_ >= ceiling_) return Status::kRefused;
  return ++last_;
}

std::uint64_t FreshnessCounter::ceiling_to_persist() const {
  // A reservation is asked for when none is left, or half of the current one is used.
  if (ceiling_ >= kFreshnessMax) return 0;
  if (ceiling_ - last_ > step_ / 2u) return 0;
  const std::uint64_t room = kFreshnessMax - last_;
  return last_ + (step_ < room ? step_ : room);
}

void FreshnessCounter::reserved(std::uint64_t persisted_ceiling) {
  if (persisted_ceiling > ceiling_ && persisted_ceiling <= kFreshnessMax) ceiling_ = persisted_ceiling;
}

}  // namespace ftskill::secoc
