// firmware/secoc/crypto_memory_board.cpp — mbedTLS's static buffer allocator, counted (see
// crypto_memory.hpp). Board build only.
#include <cstddef>
#include <cstdint>

#include "core/contract.hpp"
#include "mbedtls/memory_buffer_alloc.h"
#include "mbedtls/platform.h"
#include "secoc/crypto_memory.hpp"

namespace ftskill::secoc {
namespace {

alignas(8) std::uint8_t g_buffer[kCryptoMemoryBytes];
CryptoMemoryStatus g_status;
// The allocator's own functions, as memory_buffer_alloc_init() handed them to the platform layer.
void* (*g_allocate)(std::size_t, std::size_t) = nullptr;
void (*g_release)(void*) = nullptr;

void* counted_calloc(std::size_t n, std::size_t size) {
  if (g_status.boot_ended) {
    ++g_status.after_boot;
    return nullptr;
  }
  void* p = g_allocate == nullptr ? nullptr : g_allocate(n, size);
  if (p == nullptr) {
    ++g_status.refused_full;
    return nullptr;
  }
  ++g_status.allocations;
  g_status.bytes_served += static_cast<std::uint32_t>(n * size);
  return p;
}

void counted_free(void* p) {
  if (p == nullptr) return;
  ++g_status.releases;
  g_release(p);
}

}  // namespace

void start_crypto_memory() { start_crypto_memory(g_buffer, sizeof g_buffer); }

void start_crypto_memory(std::uint8_t* buffer, std::size_t bytes) {
  if (g_allocate != nullptr) mbedtls_memory_buffer_alloc_free();
  g_status = CryptoMemoryStatus{};
  g_status.counted = true;
  mbedtls_memory_buffer_alloc_init(buffer, bytes);  // calls the wrapped set_calloc_free below
}

void end_of_boot() { g_status.boot_ended = true; }

CryptoMemoryStatus crypto_memory_status() { return g_status; }

}  // namespace ftskill::secoc

extern "C" {
// The link wraps mbedtls_platform_set_calloc_free (cmake/mbedtls.cmake): whatever allocator
// mbedTLS is given, it gets the counting pair in front of it.
int __real_mbedtls_platform_set_calloc_free(void* (*calloc_func)(std::size_t, std::size_t), void (*free_func)(void*));
int __wrap_mbedtls_platform_set_calloc_free(void* (*calloc_func)(std::size_t, std::size_t), void (*free_func)(void*)) {
  ftskill::secoc::g_allocate = calloc_func;
  ftskill::secoc::g_release = free_func;
  return __real_mbedtls_platform_set_calloc_free(ftskill::secoc::counted_calloc, ftskill::secoc::counted_free);
}

// Reached only when the allocator finds its buffer corrupt (a header overwritten): a broken
// contract, so the one safe-state path.
void ftskill_mbedtls_exit(int /*status*/) { ftskill::contract_violation(__FILE__, __LINE__); }
}
