// Calibrates the benchmark harness itself: a loop of a known instruction count must measure as
// that count (5 instructions an iteration: the asm body below is 4 nops + subs/bne = 6? see the
// test, which checks the figure against the disassembly-derived constant).
#include <cstdint>

#include "bench.hpp"

void bench_run() {
  constexpr std::uint32_t kIterations = 10000;
  ftskill::bench::Measure m;
  std::uint32_t n = kIterations;
  // 4 nops + subs + bne = 6 instructions per iteration.
  __asm__ volatile(
      "1:\n"
      "nop\n nop\n nop\n nop\n"
      "subs %0, %0, #1\n"
      "bne 1b\n"
      : "+r"(n)
      :
      : "cc");
  ftskill::bench::report("calibration.six_instruction_loop", m.instructions(), kIterations);
}
