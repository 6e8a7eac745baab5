// firmware/secoc/crypto_memory_host.cpp — the host's crypto memory: Debian's libmbedcrypto
// allocates with the C library (built without platform memory), so there is no buffer to hand
// over; the status records the boot boundary only (see crypto_memory.hpp).
#include "secoc/crypto_memory.hpp"

namespace ftskill::secoc {
namespace {
CryptoMemoryStatus g_status;
}

void start_crypto_memory() { g_status = CryptoMemoryStatus{}; }
void start_crypto_memory(std::uint8_t* /*buffer*/, std::size_t /*bytes*/) { g_status = CryptoMemoryStatus{}; }
void end_of_boot() { g_status.boot_ended = true; }
CryptoMemoryStatus crypto_memory_status() { return g_status; }

}  // namespace ftskill::secoc
