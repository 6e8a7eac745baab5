// tests/firmware/secoc/allocation_test.cpp — on the host, libmbedcrypto allocates with the C
// library (Debian builds it without platform memory), so this suite counts the C library's
// allocations itself: calloc, malloc and realloc are interposed in this executable only (with the
// sanitizers, their allocation hook counts instead). It proves what crypto_memory.hpp promises:
// the contexts are allocated by Cmac::start(), and nothing after it, whatever the frames.
// (The board's own count, over mbedTLS's static buffer allocator, is board.bench.secoc.)
#include <cstddef>
#include <cstdint>

#include "CppUTest/TestHarness.h"
#include "secoc/authenticator.hpp"
#include "secoc/crypto_memory.hpp"
#include "secoc/rfc4493_vectors.hpp"

namespace {
volatile bool g_counting = false;
volatile std::size_t g_allocations = 0;
void count() {
  if (g_counting) g_allocations = g_allocations + 1;
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// The sanitizer runtime's hook (sanitizer/allocator_interface.h, which gcc does not install).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                         void (*)(const volatile void*));
namespace {
void on_allocation(const volatile void*, std::size_t) { count(); }
void on_release(const volatile void*) {}
const int g_hooks = __sanitizer_install_malloc_and_free_hooks(on_allocation, on_release);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
}
#endif

using namespace ftskill;
using namespace ftskill::secoc;

TEST_GROUP(CryptoAllocation) {
  void setup() override {
    g_allocations = 0;
    g_counting = false;
  }
  void teardown() override { g_counting = false; }
};

TEST(CryptoAllocation, StartAllocatesTheContextsAndNothingIsAllocatedAfterBoot) {
  start_crypto_memory();
  Cmac cmac;
  g_counting = true;
  CHECK(cmac.start() == Status::kOk);
  CHECK(cmac.set_key(rfc4493::kKey) == Status::kOk);
  g_counting = false;
  CHECK_EQUAL(2u, g_allocations);  // the AES context and the CMAC state: the allocations are seen
  end_of_boot();

  constexpr VerifiedDataId kIds[] = {{0x101, kMotionCommandProfile}, {0x601, kTransferProfile}};
  VerifierSettings settings;
  settings.failure_burst = 255;  // every forged frame reaches the MAC
  settings.failure_refill_periods = 1;
  Verifier verifier(cmac, kIds, 2, settings);
  Authenticator authenticator(cmac);
  std::uint8_t payload[24] = {1, 2, 3, 4, 5, 6, 7, 8};
  g_allocations = 0;
  g_counting = true;
  std::uint32_t accepted = 0;
  for (std::uint64_t fv = 1; fv <= 2000; ++fv) {
    verifier.start_period();
    const Result<Tag> tag = authenticator.authenticate(0x101, payload, 8, fv, 32);
    accepted += verifier.verify(0x101, payload, 8, fv, tag.value().bytes, tag.value().size()).accepted() ? 1u : 0u;
    Tag forged = tag.value();
    forged.bytes[0] ^= 1u;
    (void)verifier.verify(0x101, payload, 8, fv + 1, forged.bytes, forged.size());  // refused after its MAC
    const Result<Tag> transfer = authenticator.authenticate(0x601, payload, sizeof payload, fv, 64);
    (void)verifier.verify(0x601, payload, sizeof payload, 0, transfer.value().bytes, transfer.value().size());
  }
  std::uint8_t other_key[kKeyBytes] = {7};
  CHECK(cmac.set_key(other_key) == Status::kOk);  // a key change allocates nothing either
  cmac.clear_key();
  g_counting = false;
  CHECK_EQUAL(2000u, accepted);
  CHECK_EQUAL(0u, g_allocations);
  cmac.stop();
}
