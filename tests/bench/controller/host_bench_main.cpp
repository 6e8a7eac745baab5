// Host build of a QEMU benchmark (ports/stm32f405/bench/NAME.cpp): the same bench_run(), with the
// bench.hpp counter reading nanoseconds of CLOCK_MONOTONIC instead of QEMU instructions, so the
// host figure measures exactly the code the board figure does. Prints "bench NAME ns_per_op=X"
// (each figure includes one clock read, about 20 ns).
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "bench.hpp"
#include "core/contract.hpp"

namespace ftskill::bench {

namespace {
std::uint32_t g_overhead = 0;
std::uint64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}
}  // namespace

// Nothing is subtracted on the host: the clock read (about 20 ns) jitters more than the shortest
// blocks measured, so every figure includes one clock read.
void counter_start() { g_overhead = 0; }
// Wraps every 4.3 s; every measured block is far shorter, and the differences stay exact.
std::uint32_t counter_read() { return static_cast<std::uint32_t>(now_ns()); }
std::uint32_t counter_overhead() { return g_overhead; }

void print_line(const char* text) { std::fputs(text, stdout); }

void report(const char* name, std::uint64_t total_ns, std::uint32_t iterations) {
  std::printf("bench %s ns_per_op=%.1f iterations=%u total_ns=%llu\n", name,
              iterations == 0 ? 0.0 : static_cast<double>(total_ns) / iterations, iterations,
              static_cast<unsigned long long>(total_ns));
}

}  // namespace ftskill::bench

namespace ftskill {
[[noreturn]] void contract_violation(const char* file, int line) {
  std::fprintf(stderr, "contract violation at %s:%d\n", file, line);
  std::abort();
}
}  // namespace ftskill

int main() {
  ftskill::bench::counter_start();
  bench_run();
  std::puts("bench complete");
  return 0;
}
