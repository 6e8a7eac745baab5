// ports/stm32f405/qemu_smoke_main.cpp — composition root of the QEMU smoke image
// (ftskill-netduinoplus2.elf, QEMU's netduinoplus2) and of its safe-state test twin
// (ftskill-netduinoplus2-contract-test.elf).
//
// The board image's Application on what QEMU has (no bxCAN, SPI ADC or flash controller):
//   CAN      SLCAN (drivers/slcan) on USART2 (drivers/stm32_usart2: PA2 TX / PA3 RX, 115200 8N1):
//            connect it with a second -serial (e.g. -serial pty) and drive it from the host
//            (drivers/slcan SlcanAdapter);
//   F/T      a quiet front end (drivers/quiet_front_end): zero load, one sample a millisecond;
//   storage  none (drivers/null_storage): the GVN-PKB is loaded and pre-trained at every boot;
//   watchdog IWDG at 100 ms (QEMU ignores it).
// FTSKILL_RUN_TICKS > 0 bounds the run: after that many SysTick ticks it prints the task and
// module counters and the stack high-water mark on the console and exits through semihosting
// (tests/target/qemu_boot_test.cmake reads them). FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS > 0 (the
// test twin only) breaks a contract at that time, to prove the safe-state path
// (board.qemu.contract_violation_stops_motion).
#include <cstdint>

#include "app/application.hpp"
#include "board.hpp"
#include "core/contract.hpp"
#include "core/text_writer.hpp"
#include "image.hpp"
#include "null_storage/null_storage.hpp"
#include "quiet_front_end/quiet_front_end.hpp"
#include "slcan/slcan.hpp"
#include "stm32_usart2/stm32_usart2.hpp"

#ifndef FTSKILL_RUN_TICKS
#define FTSKILL_RUN_TICKS 0
#endif
#ifndef FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS
#define FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS 0
#endif

namespace {

using namespace ftskill;

constexpr std::uint64_t kRunTicks = FTSKILL_RUN_TICKS;
constexpr std::uint64_t kInjectContractViolationAtMs = FTSKILL_INJECT_CONTRACT_VIOLATION_AT_MS;

board::SysTickClock g_clock;
board::ConsoleUsart g_console;
board::Iwdg g_watchdog;
stm32::Usart2 g_usart2;
slcan::SlcanBus g_can(g_usart2, g_clock);
quiet::QuietFrontEnd g_front_end(g_clock);
null_storage::NullStorage g_storage;

// The safe-state hook (board::enter_safe_state): FT_STOP + FT_FAULT (contract violation, data =
// fault kind) straight to the bus, then 5 ms, pushing the SLCAN lines to USART2, before the exit.
void safe_state_hook(void* app, std::uint32_t fault_kind) {
  static_cast<Application*>(app)->emergency_stop(fault_kind);
  for (int i = 0; i < 50; ++i) {
    g_can.service();
    board::busy_wait_us(100);
  }
}

}  // namespace

int board_main() {
  board::clock_init();
  g_console.start();
  g_clock.start();
  board::print_banner(g_console);
  g_usart2.start(board::kApb1Hz);
  (void)g_can.open(500000);
  (void)g_watchdog.start(100);  // 100 ms: ten safety periods of slack, far beyond any task budget

  static ApplicationConfig config;
  config.report_to_console = kRunTicks == 0;
  static Application app(g_clock, g_console, &g_watchdog, g_can, g_front_end, g_storage, config);
  board::set_safe_state_hook(&safe_state_hook, &app);
  for (;;) {
    if (kRunTicks > 0 && g_clock.now_us() >= kRunTicks * 1000u) break;
    if (kInjectContractViolationAtMs > 0) FTSKILL_EXPECT(g_clock.now_us() < kInjectContractViolationAtMs * 1000u);
    if (!app.step()) __asm__ volatile("wfi");
  }

  app.write_report();
  board::print_stack_use(g_console);
  char buffer[64];
  TextWriter w(buffer, sizeof buffer);
  w.str("run complete ticks=").u64(kRunTicks).ch('\n');
  board::print(g_console, w);
  board::exit_run(0);
}
