// ports/stm32f405/board.hpp — the STM32F405 sensor interface board: clocks, SysTick time base,
// console USART, IWDG, the fault record and the one safe-state path.
//
// The QEMU variant (FTSKILL_QEMU=1, netduinoplus2) runs the same code except: no RCC/PWR/flash
// wait-state programming (QEMU does not emulate them and a ready-poll would hang), no CCM, and a
// semihosting exit at the end of a bounded run.
#pragma once

#include <cstdint>

#include "platform/clock.hpp"
#include "platform/serial_port.hpp"
#include "platform/watchdog.hpp"

namespace ftskill::board {

constexpr std::uint32_t kSysclkHz = 168000000u;  // 8 MHz HSE, PLL M=8 N=336 P=2 Q=7
constexpr std::uint32_t kApb1Hz = 42000000u;
constexpr std::uint32_t kApb2Hz = 84000000u;
constexpr std::uint32_t kTickHz = 1000u;
constexpr std::uint32_t kConsoleBaud = 115200u;

// 168 MHz from the 8 MHz HSE (RM0090 §7; order in docs/datasheet-facts.md, "Clock tree: 168 MHz from an 8 MHz HSE"). Skipped on
// the QEMU variant. Bounded: each ready-poll gives up after a fixed count and the board then
// runs on the 16 MHz HSI (reported by clock_ok()).
void clock_init();
bool clock_ok();

// SysTick at 1 kHz; the Clock reads milliseconds plus the down-counter for microseconds.
class SysTickClock final : public Clock {
 public:
  void start();
  std::uint64_t now_us() const override;
};

// USART1 (PA9 TX, PA10 RX, AF7), 115200 8N1, polled. write() waits for TXE per byte (bounded by
// the baud rate: 87 us a byte).
class ConsoleUsart final : public SerialPort {
 public:
  void start();
  std::size_t write(const std::uint8_t* data, std::size_t len) override;
  std::size_t read(std::uint8_t* out, std::size_t max) override;
};

// Independent watchdog on the 32 kHz LSI. Not emulated by QEMU (writes are ignored there).
class Iwdg final : public Watchdog {
 public:
  Status start(std::uint32_t timeout_ms) override;
  void kick() override;
};

// The fault record in no-init RAM: written by the fault handlers and contract_violation(), read
// and cleared at the next boot.
struct FaultRecord {
  static constexpr std::uint32_t kMagic = 0xF7541A17u;
  std::uint32_t magic;
  std::uint32_t kind;  // FaultKind
  std::uint32_t pc;
  std::uint32_t lr;
  std::uint32_t cfsr;
  std::uint32_t hfsr;
  std::uint32_t bfar;
  std::uint32_t count;  // faults recorded since the record was last cleared
};
enum FaultKind : std::uint32_t {
  kFaultNone = 0,
  kFaultHard = 1,
  kFaultMemManage = 2,
  kFaultBus = 3,
  kFaultUsage = 4,
  kFaultContract = 5,
  kFaultNmi = 6,
  kFaultUnexpectedIrq = 7,  // pc holds the exception number
};
const char* fault_kind_name(std::uint32_t kind);

// True and a copy of the record when the previous run ended in a fault.
bool last_fault(FaultRecord& out);
void clear_fault();
void record_fault(std::uint32_t kind, std::uint32_t pc, std::uint32_t lr);

// The one safe-state path: interrupts off, the hook (the composition root registers one that sends
// FT_STOP + FT_FAULT on the bus, then waits up to 2 ms for them to leave), then reset (QEMU
// variant: print the fault and exit through semihosting with a failure code). A fault inside the
// hook skips the hook the second time round.
[[noreturn]] void enter_safe_state();
void set_safe_state_hook(void (*hook)(void* context, std::uint32_t fault_kind), void* context);
// Busy wait with interrupts off (SysTick down-counter), bounded by us.
void busy_wait_us(std::uint32_t us);

// Semihosting exit (QEMU variant only; on the real board it resets).
[[noreturn]] void exit_run(int code);

// Stack painting: the untouched part of the main stack since reset, in bytes.
std::uint32_t stack_unused_bytes();
std::uint32_t stack_size_bytes();

}  // namespace ftskill::board
