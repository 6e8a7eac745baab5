// ports/stm32f405/lockstep_main.cpp — composition root of the QEMU lockstep image
// (ftskill-netduinoplus2-lockstep.elf): a host drives the whole controller over USART2.
//
// The board side of the protocol (drivers/lockstep/lockstep.hpp) is lockstep::LockstepBoard
// (ports/lockstep_board), the same loop the host's in-process board runs
// (ports/linux/sim/lockstep_host.cpp): the link, the SlcanBus on it, the link's clock and front
// end, 64 KiB of RAM flash and the Application built from the first K or tick. This file adds
// what only the QEMU machine has:
//   link     USART2 (drivers/stm32_usart2: PA2 TX / PA3 RX, 115200 8N1); the main loop sleeps in
//            WFI until a byte arrives or the next SysTick;
//   clock    SysTick runs only for the safe-state path's busy wait and the idle wake-up: the
//            Application's clock is the link's;
//   watchdog not started (the host may pause between ticks; QEMU does not model the IWDG).
// X ends the run: the Application's report, the stack high-water mark, the link counters, the X
// answer, then exit 0 through semihosting.
#include <cstdint>

#include "board.hpp"
#include "core/text_writer.hpp"
#include "image.hpp"
#include "lockstep_board/lockstep_board.hpp"
#include "stm32_usart2/stm32_usart2.hpp"

namespace {

using namespace ftskill;

board::SysTickClock g_clock;
board::ConsoleUsart g_console;
stm32::Usart2 g_usart2;
lockstep::LockstepBoard g_board(g_usart2, g_console);

// The safe-state hook (board::enter_safe_state): once the Application is built, FT_STOP +
// FT_FAULT (contract violation, data = fault kind) on the link, then 5 ms before the exit.
void safe_state_hook(void*, std::uint32_t fault_kind) {
  if (g_board.application() == nullptr) return;
  g_board.safe_state(fault_kind);
  for (int i = 0; i < 50; ++i) {
    g_board.service_can();
    board::busy_wait_us(100);
  }
}

// Sleeps until a byte arrives on USART2 (its RXNE interrupt) or the next SysTick (1 ms), whichever
// comes first. No PRIMASK around the check (the textbook race-free form): under QEMU 7.2 that form
// measured 1.3-2x slower per tick here; a lost wake-up costs at most 1 ms (stm32_usart2.hpp).
void wait_for_link() {
  if (g_usart2.arm_receive_wakeup()) return;
  __asm__ volatile("dsb\n\twfi" ::: "memory");
}

[[noreturn]] void lockstep_end() {
  board::print_stack_use(g_console);
  const lockstep::LockstepCounters& c = g_board.link().counters();
  char buffer[160];
  TextWriter w(buffer, sizeof buffer);
  w.str("lockstep complete ticks=").u64(c.ticks).str(" samples=").u64(c.samples).str(" frame_lines=")
      .u64(c.frame_lines).str(" errors=").u64(c.errors).str(" time_us=").u64(g_board.link().clock().now_us())
      .str(" flash_bytes=").u64(c.flash_bytes).ch('\n');
  board::print(g_console, w);
  (void)g_board.answer_end();
  board::exit_run(0);
}

}  // namespace

// Wake-up only: the main loop reads the byte.
extern "C" void USART2_IRQHandler() { g_usart2.on_interrupt(); }

int board_main() {
  board::clock_init();
  g_console.start();
  g_clock.start();
  board::print_banner(g_console);
  {
    char buffer[64];
    TextWriter w(buffer, sizeof buffer);
    w.str("lockstep link=usart2 storage=ram:").u64(lockstep::kFlashSize).ch('\n');
    board::print(g_console, w);
  }
  g_usart2.start(board::kApb1Hz);
  g_board.start();  // "C", "S6", "O": the first lines the host reads
  board::set_safe_state_hook(&safe_state_hook, nullptr);
  for (;;) {
    switch (g_board.serve()) {
      case lockstep::LockstepLink::Event::kEnd:
        lockstep_end();
      case lockstep::LockstepLink::Event::kNone:
        wait_for_link();
        break;
      case lockstep::LockstepLink::Event::kCell:
      case lockstep::LockstepLink::Event::kTick:
        break;
    }
  }
}
