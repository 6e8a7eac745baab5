// ports/stm32f405/main.cpp — composition root of the board image and its QEMU variant.
//
// The only place that knows every concrete type: it builds the static driver instances and hands
// them to the firmware core by reference. FTSKILL_RUN_TICKS > 0 (the QEMU smoke image) bounds the
// run: after that many SysTick ticks it prints the task counters and the stack high-water mark on
// the console and exits through semihosting.
#include <cstdint>

#include "app/application.hpp"
#include "board.hpp"
#include "core/text_writer.hpp"

#ifndef FTSKILL_RUN_TICKS
#define FTSKILL_RUN_TICKS 0
#endif
#ifndef FTSKILL_BOARD_NAME
#define FTSKILL_BOARD_NAME "stm32f405"
#endif
#ifndef FTSKILL_VERSION
#define FTSKILL_VERSION "0.0.0"
#endif

namespace {

using namespace ftskill;

board::SysTickClock g_clock;
board::ConsoleUsart g_console;
board::Iwdg g_watchdog;

void print(const TextWriter& w) {
  (void)g_console.write(reinterpret_cast<const std::uint8_t*>(w.c_str()), w.length());
}

void print_banner() {
  char buffer[128];
  TextWriter w(buffer, sizeof buffer);
  w.str("ftskill ").str(FTSKILL_VERSION).str(" board=").str(FTSKILL_BOARD_NAME)
      .str(board::clock_ok() ? " sysclk=168MHz" : " sysclk=16MHz-HSI(HSE failed)").ch('\n');
  print(w);
  board::FaultRecord f{};
  if (board::last_fault(f)) {
    w.clear();
    w.str("last fault: kind=").str(board::fault_kind_name(f.kind)).str(" pc=0x").hex32(f.pc)
        .str(" lr=0x").hex32(f.lr).str(" cfsr=0x").hex32(f.cfsr).str(" count=").u64(f.count).ch('\n');
    print(w);
    board::clear_fault();
  }
}

}  // namespace

int board_main() {
  board::clock_init();
  g_console.start();
  g_clock.start();
  print_banner();
  (void)g_watchdog.start(100);  // 100 ms: ten safety periods of slack, far beyond any task budget

  static Application app(g_clock, g_console, &g_watchdog, FTSKILL_RUN_TICKS == 0);
  for (;;) {
    if (FTSKILL_RUN_TICKS > 0 && g_clock.now_us() >= static_cast<std::uint64_t>(FTSKILL_RUN_TICKS) * 1000u) break;
    if (!app.step()) __asm__ volatile("wfi");
  }

  app.write_report();
  char buffer[96];
  TextWriter w(buffer, sizeof buffer);
  w.str("stack used=").u64(board::stack_size_bytes() - board::stack_unused_bytes()).str(" of ")
      .u64(board::stack_size_bytes()).ch('\n').str("run complete ticks=").u64(FTSKILL_RUN_TICKS).ch('\n');
  print(w);
  board::exit_run(0);
}
