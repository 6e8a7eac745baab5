// firmware/secoc/cmac.cpp — see cmac.hpp.
#include "secoc/cmac.hpp"

#include "core/contract.hpp"
#include "mbedtls/cmac.h"
#include "mbedtls/platform_util.h"

namespace ftskill::secoc {

namespace {
constexpr std::uint8_t kZeroKey[kKeyBytes] = {};
}

Cmac::Cmac() { mbedtls_cipher_init(&context_); }

void Cmac::stop() {
  mbedtls_cipher_free(&context_);  // zeroes the context, key schedule included
  mbedtls_cipher_init(&context_);
  started_ = false;
  has_key_ = false;
}

Status Cmac::start() {
  if (started_) return Status::kOk;
  const mbedtls_cipher_info_t* info = mbedtls_cipher_info_from_type(MBEDTLS_CIPHER_AES_128_ECB);
  FTSKILL_EXPECT(info != nullptr);  // AES and ECB are in every build's configuration
  const int setup = mbedtls_cipher_setup(&context_, info);
  if (setup == MBEDTLS_ERR_CIPHER_ALLOC_FAILED) return Status::kFull;
  if (setup != 0) return Status::kIoError;
  // mbedtls_cipher_cmac_starts needs a key; the zero key stands in until set_key() (has_key_ stays
  // false, so it is never used for a MAC).
  const int starts = mbedtls_cipher_cmac_starts(&context_, kZeroKey, kKeyBytes * 8u);
  if (starts != 0) {
    mbedtls_cipher_free(&context_);  // gives the cipher context back; start() may be retried
    mbedtls_cipher_init(&context_);
    return starts == MBEDTLS_ERR_CIPHER_ALLOC_FAILED ? Status::kFull : Status::kIoError;
  }
  started_ = true;
  return Status::kOk;
}

Status Cmac::set_key(const std::uint8_t (&key)[kKeyBytes]) {
  if (!started_) return Status::kRefused;
  if (mbedtls_cipher_setkey(&context_, key, static_cast<int>(kKeyBytes * 8u), MBEDTLS_ENCRYPT) != 0 ||
      mbedtls_cipher_cmac_reset(&context_) != 0) {
    clear_key();
    return Status::kIoError;
  }
  has_key_ = true;
  return Status::kOk;
}

void Cmac::clear_key() {
  has_key_ = false;
  if (started_) (void)mbedtls_cipher_setkey(&context_, kZeroKey, static_cast<int>(kKeyBytes * 8u), MBEDTLS_ENCRYPT);
}

Status Cmac::mac(const std::uint8_t* a, std::size_t a_length, const std::uint8_t* b, std::size_t b_length,
                 const std::uint8_t* c, std::size_t c_length, std::uint8_t (&out)[kMacBytes]) {
  FTSKILL_EXPECT((a != nullptr || a_length == 0) && (b != nullptr || b_length == 0) && (c != nullptr || c_length == 0));
  if (!has_key_) return Status::kRefused;
  int rc = mbedtls_cipher_cmac_reset(&context_);
  if (rc == 0 && a_length > 0) rc = mbedtls_cipher_cmac_update(&context_, a, a_length);
  if (rc == 0 && b_length > 0) rc = mbedtls_cipher_cmac_update(&context_, b, b_length);
  if (rc == 0 && c_length > 0) rc = mbedtls_cipher_cmac_update(&context_, c, c_length);
  if (rc == 0) rc = mbedtls_cipher_cmac_finish(&context_, out);
  return rc == 0 ? Status::kOk : Status::kIoError;
}

Status Cmac::truncated_mac(const std::uint8_t* message, std::size_t length, std::uint16_t bits, std::uint8_t* tag) {
  FTSKILL_EXPECT(bits >= 1 && bits <= kMacBytes * 8u && tag != nullptr);
  std::uint8_t full[kMacBytes];
  const Status s = mac(message, length, full);
  if (s == Status::kOk) truncate_mac(full, bits, tag);
  mbedtls_platform_zeroize(full, sizeof full);
  return s;
}

void truncate_mac(const std::uint8_t (&mac)[kMacBytes], std::uint16_t bits, std::uint8_t* tag) {
  FTSKILL_EXPECT(bits >= 1 && bits <= kMacBytes * 8u && tag != nullptr);
  const std::size_t n = tag_bytes(bits);
  for (std::size_t i = 0; i < n; ++i) tag[i] = mac[i];
  const unsigned spare = static_cast<unsigned>(n * 8u - bits);
  tag[n - 1] = static_cast<std::uint8_t>(tag[n - 1] & (0xFFu << spare));
}

bool tags_equal(const std::uint8_t* a, const std::uint8_t* b, std::uint16_t bits) {
  FTSKILL_EXPECT(bits >= 1 && bits <= kMacBytes * 8u && a != nullptr && b != nullptr);
  const std::size_t n = tag_bytes(bits);
  const unsigned spare = static_cast<unsigned>(n * 8u - bits);
  unsigned diff = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) diff |= static_cast<unsigned>(a[i] ^ b[i]);
  diff |= static_cast<unsigned>((a[n - 1] ^ b[n - 1]) & (0xFFu << spare) & 0xFFu);
  return diff == 0;
}

}  // namespace ftskill::secoc
