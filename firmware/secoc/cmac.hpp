// firmware/secoc/cmac.hpp — AES-128-CMAC (RFC 4493, NIST SP 800-38B) from mbedTLS, one key.
//
// Integration: at boot, after start_crypto_memory(), call start() once (it sets up mbedTLS's
// AES-128-ECB cipher and its CMAC state: the only two allocations, crypto_memory.hpp), then
// set_key() when a key is provisioned. Every MAC after that reuses the same contexts
// (mbedtls_cipher_cmac_reset, update, finish) and allocates nothing. A key change is
// mbedtls_cipher_setkey on the same context: no allocation either (mbedtls_cipher_cmac_starts,
// which allocates a new CMAC state at every call, runs once, in start()).
// The same code runs on the host, over Debian's libmbedcrypto 2.28.3, and on the board, over the
// same version's sources (docs/security.md, "Crypto from mbedTLS").
//
// No key: until set_key(), and after clear_key(), every MAC call returns Status::kRefused and
// computes nothing (the module's "no key" state, which the verifier reports as its own reason).
//
// Cost (QEMU instructions on the board image, board.bench.secoc; docs/performance.md,
// "Authentication"): mbedTLS 2.28 derives the CMAC subkeys again in every finish, so a MAC over n
// bytes costs max(1, ceil(n / 16)) + 1 AES-128 block encryptions, about 980 instructions each
// (tables in flash), plus about 960 for the calls around them: 2,920 for 16 bytes, 3,890 for 32.
// Stack: about 250 B for a MAC down to the AES rounds (the compiler's stack usage: finish 96 B, the
// AES round function 104 B). No allocation. Not reentrant: one MAC at a time per Cmac.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mbedtls/cipher.h"
#include "platform/status.hpp"

namespace ftskill::secoc {

inline constexpr std::size_t kKeyBytes = 16;    // AES-128
inline constexpr std::size_t kMacBytes = 16;    // a full CMAC (one AES block)

class Cmac {
 public:
  // No destructor on purpose: a Cmac on the board is a static that lives as long as the image (a
  // destructor would register an exit handler), so nothing frees its contexts there. Host code and
  // tests that end one call stop().
  Cmac();
  Cmac(const Cmac&) = delete;
  Cmac& operator=(const Cmac&) = delete;

  // Boot only. Sets up the cipher and the CMAC state (two allocations). kOk; kOk again if already
  // started (nothing allocated); kFull when the crypto memory refused (ran out, or after boot);
  // kIoError if mbedTLS fails otherwise. No key yet.
  [[nodiscard]] Status start();
  bool started() const { return started_; }
  // Gives the contexts back to the crypto memory and forgets the key; start() may follow.
  void stop();

  // Loads a 128-bit key (kRefused before start()). No allocation; O(1): one AES key expansion.
  [[nodiscard]] Status set_key(const std::uint8_t (&key)[kKeyBytes]);
  // Forgets the key (the context holds a zero key afterwards); has_key() is false.
  void clear_key();
  bool has_key() const { return has_key_; }

  // The full 128-bit MAC over the concatenation of up to three parts (a null part of length 0 is
  // skipped; a null part with a length is a contract violation). kRefused without a key, kIoError
  // if mbedTLS fails (not seen after a successful start()).
  [[nodiscard]] Status mac(const std::uint8_t* a, std::size_t a_length, const std::uint8_t* b, std::size_t b_length,
                           const std::uint8_t* c, std::size_t c_length, std::uint8_t (&out)[kMacBytes]);
  // One part: AES-CMAC over a byte span.
  [[nodiscard]] Status mac(const std::uint8_t* message, std::size_t length, std::uint8_t (&out)[kMacBytes]) {
    return mac(message, length, nullptr, 0, nullptr, 0, out);
  }
  // The MAC truncated to its first `bits` bits (1..128, contract), as AUTOSAR SecOC truncates:
  // the most significant bits, in order; ceil(bits / 8) bytes are written to `tag`, the unused low
  // bits of the last byte are 0.
  [[nodiscard]] Status truncated_mac(const std::uint8_t* message, std::size_t length, std::uint16_t bits, std::uint8_t* tag);

 private:
  mbedtls_cipher_context_t context_;
  bool started_ = false;
  bool has_key_ = false;
};

// The bytes a truncated MAC of `bits` bits occupies: ceil(bits / 8).
constexpr std::size_t tag_bytes(std::uint16_t bits) { return (static_cast<std::size_t>(bits) + 7u) / 8u; }
// Copies the first `bits` bits of a full MAC to `tag` (see truncated_mac). bits 1..128 (contract).
void truncate_mac(const std::uint8_t (&mac)[kMacBytes], std::uint16_t bits, std::uint8_t* tag);
// True when the first `bits` bits of `a` and `b` are equal; time independent of where they differ.
bool tags_equal(const std::uint8_t* a, const std::uint8_t* b, std::uint16_t bits);

}  // namespace ftskill::secoc
