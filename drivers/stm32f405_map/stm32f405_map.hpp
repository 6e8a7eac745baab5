// drivers/stm32f405_map/stm32f405_map.hpp — the STM32F405's memory map: every peripheral register
// address the board's drivers and the port (ports/stm32f405) touch, in one place.
//
// Bases from the reference manual's memory map, offsets from each peripheral's register map, the
// Cortex-M4 core registers (SysTick, SCB, NVIC) from the ARMv7-M architecture: docs/datasheet-facts.md
// ("Memory map and clock enables", "Cortex-M4 core registers") states them with their sources.
// docs/board.md lists what each peripheral is wired to. Names are the manual's, in the project's
// style (kRccAhb1enr = RCC_AHB1ENR).
//
// Nothing here touches hardware by itself: reg() is the one way a board driver reads or writes a
// register (a volatile 32-bit access; on the host build it compiles but must never run, since
// the addresses are not mapped there). Peripherals with several instances (GPIO, USART) give the
// instance's base and the registers' offsets; add base + offset. Header-only, no state.
#pragma once

#include <cstdint>

namespace ftskill::stm32f405 {

// One 32-bit register at address.
inline volatile std::uint32_t& reg(std::uint32_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// ---- Cortex-M4 core ----------------------------------------------------------------------------
constexpr std::uint32_t kSysTickCtrl = 0xE000E010u;
constexpr std::uint32_t kSysTickLoad = 0xE000E014u;
constexpr std::uint32_t kSysTickVal = 0xE000E018u;
constexpr std::uint32_t kScbCpacr = 0xE000ED88u;
constexpr std::uint32_t kScbAircr = 0xE000ED0Cu;
constexpr std::uint32_t kScbShcsr = 0xE000ED24u;
constexpr std::uint32_t kScbCfsr = 0xE000ED28u;
constexpr std::uint32_t kScbHfsr = 0xE000ED2Cu;
constexpr std::uint32_t kScbMmfar = 0xE000ED34u;
constexpr std::uint32_t kScbBfar = 0xE000ED38u;
// NVIC: set-enable, clear-enable and clear-pending registers of IRQs 0..31 (ISER0...) and
// 32..63 (ISER1...): bit (irq mod 32) of word (irq / 32).
constexpr std::uint32_t kNvicIser0 = 0xE000E100u;
constexpr std::uint32_t kNvicIser1 = 0xE000E104u;
constexpr std::uint32_t kNvicIcer1 = 0xE000E184u;
constexpr std::uint32_t kNvicIcpr1 = 0xE000E284u;

// Device interrupt numbers (RM0090 Table 61) the board uses.
constexpr std::uint32_t kIrqExti0 = 6;
constexpr std::uint32_t kIrqUsart2 = 38;

// ---- APB1 --------------------------------------------------------------------------------------
constexpr std::uint32_t kTim2Base = 0x40000000u;  // instruction counting under QEMU -icount
constexpr std::uint32_t kIwdgKr = 0x40003000u;
constexpr std::uint32_t kIwdgPr = 0x40003004u;
constexpr std::uint32_t kIwdgRlr = 0x40003008u;
constexpr std::uint32_t kIwdgSr = 0x4000300Cu;
constexpr std::uint32_t kUsart2Base = 0x40004400u;
constexpr std::uint32_t kCan1Base = 0x40006400u;  // the bxCAN register block (drivers/bxcan)
constexpr std::uint32_t kPwrCr = 0x40007000u;

// ---- APB2 --------------------------------------------------------------------------------------
constexpr std::uint32_t kUsart1Base = 0x40011000u;
constexpr std::uint32_t kSpi1Base = 0x40013000u;
constexpr std::uint32_t kSyscfgExticr1 = 0x40013808u;
constexpr std::uint32_t kExtiImr = 0x40013C00u;
constexpr std::uint32_t kExtiFtsr = 0x40013C0Cu;
constexpr std::uint32_t kExtiPr = 0x40013C14u;

// ---- AHB1 --------------------------------------------------------------------------------------
constexpr std::uint32_t kGpioaBase = 0x40020000u;
constexpr std::uint32_t kGpiobBase = 0x40020400u;
constexpr std::uint32_t kRccBase = 0x40023800u;
constexpr std::uint32_t kRccCr = kRccBase + 0x00;
constexpr std::uint32_t kRccPllcfgr = kRccBase + 0x04;
constexpr std::uint32_t kRccCfgr = kRccBase + 0x08;
constexpr std::uint32_t kRccAhb1enr = kRccBase + 0x30;
constexpr std::uint32_t kRccApb1enr = kRccBase + 0x40;
constexpr std::uint32_t kRccApb2enr = kRccBase + 0x44;
constexpr std::uint32_t kFlashIfBase = 0x40023C00u;  // the flash interface (drivers/stm32_flash)
constexpr std::uint32_t kFlashAcr = kFlashIfBase + 0x00;

// ---- register offsets within an instance -------------------------------------------------------
// GPIO port
constexpr std::uint32_t kGpioModer = 0x00;
constexpr std::uint32_t kGpioOdr = 0x14;
constexpr std::uint32_t kGpioAfrl = 0x20;
constexpr std::uint32_t kGpioAfrh = 0x24;
// USART
constexpr std::uint32_t kUsartSr = 0x00;
constexpr std::uint32_t kUsartDr = 0x04;
constexpr std::uint32_t kUsartBrr = 0x08;
constexpr std::uint32_t kUsartCr1 = 0x0C;
// SPI
constexpr std::uint32_t kSpiCr1 = 0x00;
constexpr std::uint32_t kSpiSr = 0x08;
constexpr std::uint32_t kSpiDr = 0x0C;
// TIM2..5
constexpr std::uint32_t kTimCr1 = 0x00;
constexpr std::uint32_t kTimEgr = 0x14;
constexpr std::uint32_t kTimCnt = 0x24;
constexpr std::uint32_t kTimPsc = 0x28;
constexpr std::uint32_t kTimArr = 0x2C;

// ---- bits used by more than one file -----------------------------------------------------------
constexpr std::uint32_t kUsartSrRxne = 1u << 5;
constexpr std::uint32_t kUsartSrTxe = 1u << 7;
constexpr std::uint32_t kUsartCr1Rxneie = 1u << 5;
constexpr std::uint32_t kUsartCr1Enable = (1u << 13) | (1u << 3) | (1u << 2);  // UE, TE, RE

}  // namespace ftskill::stm32f405
