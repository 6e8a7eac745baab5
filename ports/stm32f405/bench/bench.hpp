// ports/stm32f405/bench/bench.hpp — instruction-count benchmarks on the QEMU board image.
//
// Each bench/NAME.cpp defines `void bench_run()` and becomes its own image bench-NAME.elf (QEMU
// variant only). Run under `qemu-system-arm -M netduinoplus2 -icount shift=0`: then QEMU advances
// virtual time by exactly 1 ns per instruction, and TIM2, clocked from it, counts instructions.
// The figures are QEMU instruction counts, not Cortex-M4 cycle counts (no wait states, no
// pipeline effects): quote them as such (docs/performance.md).
//
// Usage inside bench_run():
//   ftskill::bench::Measure m;            // starts counting
//   ... code under test, N times ...
//   ftskill::bench::report("fuzzy.classify", m.instructions(), N);
// report() prints "bench NAME instructions_per_op=X iterations=N total=T" on USART1, with the
// counter's own overhead (a start and a read) removed.
#pragma once

#include <cstdint>

namespace ftskill::bench {

// TIM2 as a free-running 32-bit counter of instructions (under -icount shift=0).
void counter_start();
std::uint32_t counter_read();
std::uint32_t counter_overhead();  // instructions of one counter_read() pair, measured at start

class Measure {
 public:
  Measure() : start_(counter_read()) {}
  std::uint32_t instructions() const { return counter_read() - start_ - counter_overhead(); }

 private:
  std::uint32_t start_;
};

void report(const char* name, std::uint64_t total_instructions, std::uint32_t iterations);
void print_line(const char* text);

}  // namespace ftskill::bench

void bench_run();  // defined by each bench/NAME.cpp
