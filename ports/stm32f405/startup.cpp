// ports/stm32f405/startup.cpp — vector table, reset handler and fault entry for the STM32F405.
//
// Reset order: FPU on (before any float instruction, or the core takes a NOCP UsageFault), paint
// the stack for the high-water mark, copy .data, zero .bss (.noinit is left alone), run static
// constructors, enable the configurable fault handlers, then board_main(). -Wpedantic forbids
// calling main() from C++, hence board_main().
#include <cstdint>

#include "board.hpp"
#include "core/contract.hpp"
#include "stm32f405_map/stm32f405_map.hpp"

extern "C" {
extern std::uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end;
extern std::uint32_t __stack_bottom, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

[[noreturn]] void reset_handler();
void default_handler();
void nmi_handler();
void hard_fault_handler();
void mem_manage_handler();
void bus_fault_handler();
void usage_fault_handler();
void systick_handler();  // board.cpp
[[noreturn]] void fault_entry(const std::uint32_t* frame, std::uint32_t kind);

// Device interrupts are weak: a driver defines the CMSIS-named handler it needs.
#define FTSKILL_WEAK_IRQ(name) void name() __attribute__((weak, alias("default_handler")))
FTSKILL_WEAK_IRQ(WWDG_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI0_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI1_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI2_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI3_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI4_IRQHandler);
FTSKILL_WEAK_IRQ(CAN1_TX_IRQHandler);
FTSKILL_WEAK_IRQ(CAN1_RX0_IRQHandler);
FTSKILL_WEAK_IRQ(CAN1_RX1_IRQHandler);
FTSKILL_WEAK_IRQ(CAN1_SCE_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI9_5_IRQHandler);
FTSKILL_WEAK_IRQ(TIM2_IRQHandler);
FTSKILL_WEAK_IRQ(SPI1_IRQHandler);
FTSKILL_WEAK_IRQ(SPI2_IRQHandler);
FTSKILL_WEAK_IRQ(USART1_IRQHandler);
FTSKILL_WEAK_IRQ(USART2_IRQHandler);
FTSKILL_WEAK_IRQ(USART3_IRQHandler);
FTSKILL_WEAK_IRQ(EXTI15_10_IRQHandler);
FTSKILL_WEAK_IRQ(DMA2_Stream0_IRQHandler);
FTSKILL_WEAK_IRQ(DMA2_Stream3_IRQHandler);
#undef FTSKILL_WEAK_IRQ
}

namespace {

using Handler = void (*)();
constexpr int kDeviceIrqs = 82;  // STM32F405: IRQ 0 (WWDG) .. 81 (FPU)

struct VectorTable {
  void* initial_sp;
  Handler core[15];
  Handler irq[kDeviceIrqs];
};

constexpr VectorTable make_table() {
  VectorTable t{&__stack_top,
                {reset_handler, nmi_handler, hard_fault_handler, mem_manage_handler, bus_fault_handler,
                 usage_fault_handler, nullptr, nullptr, nullptr, nullptr, default_handler /* SVC */,
                 default_handler /* DebugMon */, nullptr, default_handler /* PendSV */, systick_handler},
                {}};
  for (Handler& h : t.irq) h = default_handler;
  t.irq[0] = WWDG_IRQHandler;
  t.irq[6] = EXTI0_IRQHandler;
  t.irq[7] = EXTI1_IRQHandler;
  t.irq[8] = EXTI2_IRQHandler;
  t.irq[9] = EXTI3_IRQHandler;
  t.irq[10] = EXTI4_IRQHandler;
  t.irq[19] = CAN1_TX_IRQHandler;
  t.irq[20] = CAN1_RX0_IRQHandler;
  t.irq[21] = CAN1_RX1_IRQHandler;
  t.irq[22] = CAN1_SCE_IRQHandler;
  t.irq[23] = EXTI9_5_IRQHandler;
  t.irq[28] = TIM2_IRQHandler;
  t.irq[35] = SPI1_IRQHandler;
  t.irq[36] = SPI2_IRQHandler;
  t.irq[37] = USART1_IRQHandler;
  t.irq[38] = USART2_IRQHandler;
  t.irq[39] = USART3_IRQHandler;
  t.irq[40] = EXTI15_10_IRQHandler;
  t.irq[56] = DMA2_Stream0_IRQHandler;
  t.irq[59] = DMA2_Stream3_IRQHandler;
  return t;
}

}  // namespace

__attribute__((section(".isr_vector"), used)) const VectorTable g_vector_table = make_table();

int board_main();  // the image's root: board_main.cpp, qemu_smoke_main.cpp or lockstep_main.cpp

extern "C" [[noreturn]] void reset_handler() {
  using namespace ftskill::stm32f405;
  reg(kScbCpacr) |= 0xFu << 20;  // CP10, CP11 full access
  __asm__ volatile("dsb\n isb" ::: "memory");

  // Paint the stack below the current frame (leave 64 bytes for this function).
  std::uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = &__stack_bottom; p < sp - 16; ++p) *p = 0xA5A5A5A5u;

  for (std::uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  for (auto** ctor = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();

  reg(kScbShcsr) |= (1u << 16) | (1u << 17) | (1u << 18);  // MemManage, BusFault, UsageFault on
  (void)board_main();
  ftskill::board::exit_run(0);
}

// Fault entry: pick the stack the exception frame went to, pass it with the fault kind.
#define FTSKILL_FAULT_ENTRY(name, kind)                 \
  extern "C" __attribute__((naked)) void name() {       \
    __asm__ volatile(                                   \
        "tst lr, #4\n"                                  \
        "ite eq\n"                                      \
        "mrseq r0, msp\n"                               \
        "mrsne r0, psp\n"                               \
        "mov r1, #" #kind "\n"                          \
        "b fault_entry\n");                             \
  }
FTSKILL_FAULT_ENTRY(hard_fault_handler, 1)
FTSKILL_FAULT_ENTRY(mem_manage_handler, 2)
FTSKILL_FAULT_ENTRY(bus_fault_handler, 3)
FTSKILL_FAULT_ENTRY(usage_fault_handler, 4)
FTSKILL_FAULT_ENTRY(nmi_handler, 6)
#undef FTSKILL_FAULT_ENTRY

// An interrupt nobody claimed: record its exception number (IPSR) as the "pc" and go safe.
extern "C" void default_handler() {
  std::uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  ftskill::board::record_fault(ftskill::board::kFaultUnexpectedIrq, ipsr, 0);
  ftskill::board::enter_safe_state();
}

extern "C" [[noreturn]] void fault_entry(const std::uint32_t* frame, std::uint32_t kind) {
  // Exception frame: r0 r1 r2 r3 r12 lr pc xpsr
  ftskill::board::record_fault(kind, frame[6], frame[5]);
  ftskill::board::enter_safe_state();
}

// No C++ runtime on the board: a pure virtual call is a contract violation.
extern "C" void __cxa_pure_virtual() { ftskill::contract_violation("pure virtual", 0); }
