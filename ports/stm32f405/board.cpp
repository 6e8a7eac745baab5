#include "board.hpp"

#include "core/contract.hpp"
#include "core/text_writer.hpp"
#include "stm32f405_map/stm32f405_map.hpp"

#ifndef FTSKILL_QEMU
#define FTSKILL_QEMU 0
#endif

namespace ftskill::board {

using namespace ftskill::stm32f405;

namespace {

volatile std::uint64_t g_ticks_ms = 0;
bool g_clock_ok = false;

// The fault record: in .noinit, so reset_handler leaves it alone and it survives a reset.
__attribute__((section(".noinit"))) FaultRecord g_fault_record;

constexpr std::uint32_t kSysTickReload = kSysclkHz / kTickHz - 1;
constexpr std::uint32_t kStackPaint = 0xA5A5A5A5u;

bool wait_for(std::uint32_t address, std::uint32_t mask, std::uint32_t value) {
  for (std::uint32_t i = 0; i < 1000000u; ++i) {
    if ((reg(address) & mask) == value) return true;
  }
  return false;
}

}  // namespace

void clock_init() {
#if FTSKILL_QEMU
  g_clock_ok = true;  // QEMU's SysTick already runs at 168 MHz; RCC is not emulated
#else
  reg(kRccCr) |= 1u << 16;  // HSEON
  if (!wait_for(kRccCr, 1u << 17, 1u << 17)) return;  // HSERDY; stay on HSI
  reg(kRccApb1enr) |= 1u << 28;  // PWREN
  reg(kPwrCr) |= 1u << 14;       // VOS: scale 1, needed above 144 MHz
  // 5 wait states at 168 MHz / 3.3 V, prefetch and caches on; before raising the clock.
  reg(kFlashAcr) = 5u | (1u << 8) | (1u << 9) | (1u << 10);
  // AHB /1, APB1 /4 (42 MHz), APB2 /2 (84 MHz)
  reg(kRccCfgr) = (reg(kRccCfgr) & ~0xFCF0u) | (5u << 10) | (4u << 13);
  reg(kRccPllcfgr) = 0x07405408u;  // PLLM 8, PLLN 336, PLLP /2, HSE source, PLLQ 7
  reg(kRccCr) |= 1u << 24;          // PLLON
  if (!wait_for(kRccCr, 1u << 25, 1u << 25)) return;  // PLLRDY
  reg(kRccCfgr) = (reg(kRccCfgr) & ~3u) | 2u;         // SW = PLL
  if (!wait_for(kRccCfgr, 0xCu, 0x8u)) return;        // SWS = PLL
  g_clock_ok = true;
#endif
}

bool clock_ok() { return g_clock_ok; }

void SysTickClock::start() {
  reg(kSysTickLoad) = kSysTickReload;
  reg(kSysTickVal) = 0;
  reg(kSysTickCtrl) = 0x7u;  // processor clock, interrupt, enable
}

std::uint64_t SysTickClock::now_us() const {
  // Read the tick count on both sides of the down-counter: equal reads mean no tick in between.
  for (;;) {
    const std::uint64_t before = g_ticks_ms;
    const std::uint32_t val = reg(kSysTickVal);
    const std::uint64_t after = g_ticks_ms;
    if (before == after) {
      const std::uint32_t elapsed_cycles = kSysTickReload - (val > kSysTickReload ? kSysTickReload : val);
      return before * 1000u + elapsed_cycles / (kSysclkHz / 1000000u);
    }
  }
}

void ConsoleUsart::start() {
  reg(kRccAhb1enr) |= 1u << 0;  // GPIOA
  reg(kRccApb2enr) |= 1u << 4;  // USART1
  volatile std::uint32_t& moder = reg(kGpioaBase + kGpioModer);
  moder = (moder & ~(0xFu << 18)) | (0xAu << 18);  // PA9, PA10 alternate function
  volatile std::uint32_t& afrh = reg(kGpioaBase + kGpioAfrh);
  afrh = (afrh & ~(0xFFu << 4)) | (0x77u << 4);  // AF7
  reg(kUsart1Base + kUsartBrr) = (kApb2Hz + kConsoleBaud / 2) / kConsoleBaud;  // 729 = 45 + 9/16
  reg(kUsart1Base + kUsartCr1) = (1u << 13) | (1u << 3) | (1u << 2);          // UE, TE, RE
}

std::size_t ConsoleUsart::write(const std::uint8_t* data, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) {
    if (!wait_for(kUsart1Base + kUsartSr, 1u << 7, 1u << 7)) return i;  // TXE
    reg(kUsart1Base + kUsartDr) = data[i];
  }
  return len;
}

std::size_t ConsoleUsart::read(std::uint8_t* out, std::size_t max) {
  std::size_t n = 0;
  while (n < max && (reg(kUsart1Base + kUsartSr) & (1u << 5)) != 0) {  // RXNE
    out[n++] = static_cast<std::uint8_t>(reg(kUsart1Base + kUsartDr) & 0xFFu);
  }
  return n;
}

Status Iwdg::start(std::uint32_t timeout_ms) {
  // timeout = 4 * 2^PR * (RL + 1) / 32 kHz; PR = 3 (/32) gives 1 ms per count, up to 4096 ms.
  if (timeout_ms == 0 || timeout_ms > 4096) return Status::kInvalidArgument;
  reg(kIwdgKr) = 0xCCCCu;  // start
  reg(kIwdgKr) = 0x5555u;  // unlock PR, RLR
  (void)wait_for(kIwdgSr, 0x3u, 0u);
  reg(kIwdgPr) = 3u;
  reg(kIwdgRlr) = timeout_ms - 1u;
  (void)wait_for(kIwdgSr, 0x3u, 0u);
  reg(kIwdgKr) = 0xAAAAu;
  return Status::kOk;
}

void Iwdg::kick() { reg(kIwdgKr) = 0xAAAAu; }

const char* fault_kind_name(std::uint32_t kind) {
  switch (kind) {
    case kFaultHard: return "hardfault";
    case kFaultMemManage: return "memmanage";
    case kFaultBus: return "busfault";
    case kFaultUsage: return "usagefault";
    case kFaultContract: return "contract";
    case kFaultNmi: return "nmi";
    case kFaultUnexpectedIrq: return "unexpected-irq";
    default: return "unknown";
  }
}

bool last_fault(FaultRecord& out) {
  if (g_fault_record.magic != FaultRecord::kMagic) return false;
  out = g_fault_record;
  return true;
}

void clear_fault() { g_fault_record.magic = 0; g_fault_record.count = 0; }

void record_fault(std::uint32_t kind, std::uint32_t pc, std::uint32_t lr) {
  const std::uint32_t previous = g_fault_record.magic == FaultRecord::kMagic ? g_fault_record.count : 0;
  g_fault_record.kind = kind;
  g_fault_record.pc = pc;
  g_fault_record.lr = lr;
  g_fault_record.cfsr = reg(kScbCfsr);
  g_fault_record.hfsr = reg(kScbHfsr);
  g_fault_record.bfar = reg(kScbBfar);
  g_fault_record.count = previous + 1;
  g_fault_record.magic = FaultRecord::kMagic;
}

[[noreturn]] void exit_run(int code) {
#if FTSKILL_QEMU
  // Semihosting SYS_EXIT_EXTENDED (0x20): {ADP_Stopped_ApplicationExit, code}.
  static std::uint32_t block[2];
  block[0] = 0x20026u;
  block[1] = static_cast<std::uint32_t>(code);
  register std::uint32_t r0 __asm__("r0") = 0x20u;
  register std::uint32_t* r1 __asm__("r1") = block;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
#else
  (void)code;
#endif
  reg(kScbAircr) = 0x05FA0004u;  // SYSRESETREQ
  for (;;) {
  }
}

namespace {
void (*g_safe_state_hook)(void*, std::uint32_t) = nullptr;
void* g_safe_state_context = nullptr;
volatile bool g_in_safe_state = false;
}  // namespace

void set_safe_state_hook(void (*hook)(void*, std::uint32_t), void* context) {
  g_safe_state_hook = hook;
  g_safe_state_context = context;
}

void busy_wait_us(std::uint32_t us) {
  // Count SysTick reload periods by hand: its interrupt is masked here.
  std::uint32_t last = reg(kSysTickVal);
  std::uint64_t elapsed_cycles = 0;
  const std::uint64_t target = static_cast<std::uint64_t>(us) * (kSysclkHz / 1000000u);
  for (std::uint32_t guard = 0; elapsed_cycles < target && guard < 100000000u; ++guard) {
    const std::uint32_t now = reg(kSysTickVal);
    elapsed_cycles += now <= last ? last - now : last + (kSysTickReload + 1u) - now;
    last = now;
  }
}

[[noreturn]] void enter_safe_state() {
  __asm__ volatile("cpsid i" ::: "memory");
  // Motion outputs off first: FT_STOP + FT_FAULT through the hook, once.
  if (!g_in_safe_state && g_safe_state_hook != nullptr) {
    g_in_safe_state = true;
    FaultRecord record{};
    g_safe_state_hook(g_safe_state_context, last_fault(record) ? record.kind : kFaultContract);
  }
#if FTSKILL_QEMU
  FaultRecord f{};
  if (last_fault(f)) {
    char buffer[128];
    TextWriter w(buffer, sizeof buffer);
    w.str("FAULT kind=").str(fault_kind_name(f.kind)).str(" pc=0x").hex32(f.pc).str(" lr=0x").hex32(f.lr)
        .str(" cfsr=0x").hex32(f.cfsr).ch('\n');
    ConsoleUsart console;
    (void)console.write(reinterpret_cast<const std::uint8_t*>(w.c_str()), w.length());
  }
  exit_run(3);
#else
  exit_run(0);  // resets: the fault record survives, the next boot reports it
#endif
}

extern "C" std::uint32_t __stack_bottom;
extern "C" std::uint32_t __stack_top;

std::uint32_t stack_size_bytes() {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(&__stack_bottom));
}

std::uint32_t stack_unused_bytes() {
  const std::uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(p) -
                                    reinterpret_cast<std::uintptr_t>(&__stack_bottom));
}

extern "C" void systick_handler() { g_ticks_ms = g_ticks_ms + 1; }

}  // namespace ftskill::board

namespace ftskill {

[[noreturn]] void contract_violation(const char* file, int line) {
  (void)file;
  std::uint32_t lr;
  __asm__ volatile("mov %0, lr" : "=r"(lr));
  board::record_fault(board::kFaultContract, static_cast<std::uint32_t>(line), lr);
  board::enter_safe_state();
}

}  // namespace ftskill
