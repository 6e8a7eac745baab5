// ports/stm32f405/bench/bench_main.cpp — entry of the benchmark images (see bench.hpp).
#include <cstdint>

#include "../board.hpp"
#include "bench.hpp"
#include "core/text_writer.hpp"
#include "stm32f405_map/stm32f405_map.hpp"

namespace ftskill::bench {

namespace {
board::ConsoleUsart g_console;
std::uint32_t g_overhead = 0;
using stm32f405::reg;
constexpr std::uint32_t kTimCr1 = stm32f405::kTim2Base + stm32f405::kTimCr1;
constexpr std::uint32_t kTimEgr = stm32f405::kTim2Base + stm32f405::kTimEgr;
constexpr std::uint32_t kTimCnt = stm32f405::kTim2Base + stm32f405::kTimCnt;
constexpr std::uint32_t kTimPsc = stm32f405::kTim2Base + stm32f405::kTimPsc;
constexpr std::uint32_t kTimArr = stm32f405::kTim2Base + stm32f405::kTimArr;
}  // namespace

void counter_start() {
  reg(stm32f405::kRccApb1enr) |= 1u << 0;  // TIM2EN
  reg(kTimPsc) = 0;
  reg(kTimArr) = 0xFFFFFFFFu;
  reg(kTimEgr) = 1u;  // update: load PSC
  reg(kTimCnt) = 0;
  reg(kTimCr1) = 1u;  // CEN
  // Overhead of an empty measurement, subtracted from every figure.
  const std::uint32_t a = counter_read();
  const std::uint32_t b = counter_read();
  g_overhead = b - a;
}

std::uint32_t counter_read() { return reg(kTimCnt); }
std::uint32_t counter_overhead() { return g_overhead; }

void print_line(const char* text) {
  std::uint32_t n = 0;
  while (text[n] != '\0') ++n;
  (void)g_console.write(reinterpret_cast<const std::uint8_t*>(text), n);
}

void report(const char* name, std::uint64_t total_instructions, std::uint32_t iterations) {
  char buffer[160];
  TextWriter w(buffer, sizeof buffer);
  const std::uint64_t per_op_x10 = iterations == 0 ? 0 : total_instructions * 10 / iterations;
  w.str("bench ").str(name).str(" instructions_per_op=").fixed(static_cast<std::int64_t>(per_op_x10), 1)
      .str(" iterations=").u64(iterations).str(" total=").u64(total_instructions).ch('\n');
  print_line(w.c_str());
}

}  // namespace ftskill::bench

int board_main() {
  ftskill::bench::g_console.start();
  ftskill::bench::counter_start();
  ftskill::bench::print_line("bench start\n");
  bench_run();
  ftskill::bench::print_line("bench complete\n");
  ftskill::board::exit_run(0);
}
