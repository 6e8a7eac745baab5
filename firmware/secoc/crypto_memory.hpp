// firmware/secoc/crypto_memory.hpp — where mbedTLS gets its memory: once, at boot.
//
// mbedTLS's cipher and CMAC layers allocate their contexts through mbedtls_calloc (an AES context
// of 280 B and a CMAC state of 36 B on the board, two allocations for each Cmac::start()). On the
// board, mbedtls_calloc is mbedTLS's own allocator (memory_buffer_alloc.c) over the static buffer
// below, and every call goes through a counter (the link wraps mbedtls_platform_set_calloc_free,
// cmake/mbedtls.cmake): after end_of_boot() every allocation is refused (returns null, so the
// mbedTLS call fails with its allocation error) and counted, so "nothing is allocated after boot"
// is a counter a test and a status report can read, not a hope. No malloc reaches the image
// (board.image.heap_symbols_fail_the_build still guards it).
//
// On the host the same module code links Debian's libmbedcrypto, which is built without platform
// memory: its calloc is the C library's. The host status says so (counted = false); the host tests
// count the C library's allocations themselves (tests/firmware/secoc/allocation_test.cpp).
//
// Thread model: call start_crypto_memory() and every Cmac::start() from the boot path, before the
// scheduler runs; nothing here is called from an interrupt.
// Cost: O(1) per call; the allocator's own first-fit search walks at most a handful of blocks.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill::secoc {

// The static buffer's size on the board. One Cmac needs 384 B of it (two blocks with their 32 B
// headers, 8-byte aligned; board.bench.secoc measures it: "crypto_memory.minimum_bytes"): 512 B
// holds one Cmac with room to spare, and the allocator is refused (counted) past it.
inline constexpr std::size_t kCryptoMemoryBytes = 512;

struct CryptoMemoryStatus {
  bool counted = false;           // false on the host (libmbedcrypto uses the C library there)
  bool boot_ended = false;        // end_of_boot() was called
  std::uint32_t allocations = 0;  // allocations served
  std::uint32_t releases = 0;     // frees of served blocks
  std::uint32_t bytes_served = 0; // bytes asked for by the served allocations
  std::uint32_t refused_full = 0; // allocations the buffer could not serve (it ran out)
  std::uint32_t after_boot = 0;   // allocations asked for after end_of_boot(), all refused
};

// Hands mbedTLS the module's static buffer (board; nothing on the host). Call once at boot,
// before any Cmac::start(). Calling it again starts over with an empty buffer and zero counters:
// only valid when every Cmac that allocated from the previous one is gone (contract not checked).
void start_crypto_memory();
// The same over a caller's buffer (a bench measuring the smallest buffer that serves one Cmac).
void start_crypto_memory(std::uint8_t* buffer, std::size_t bytes);
// From now on every allocation is refused and counted in after_boot.
void end_of_boot();
CryptoMemoryStatus crypto_memory_status();

}  // namespace ftskill::secoc
