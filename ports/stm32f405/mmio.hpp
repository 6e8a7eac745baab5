// ports/stm32f405/mmio.hpp — register access and the STM32F405 addresses this port touches.
// Addresses and bits: ../shared/notes/datasheets.md (RM0090, CMSIS stm32f405xx.h).
#pragma once

#include <cstdint>

namespace ftskill::board {

inline volatile std::uint32_t& reg(std::uint32_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// Core peripherals (ARMv7-M)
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

// RCC
constexpr std::uint32_t kRccBase = 0x40023800u;
constexpr std::uint32_t kRccCr = kRccBase + 0x00;
constexpr std::uint32_t kRccPllcfgr = kRccBase + 0x04;
constexpr std::uint32_t kRccCfgr = kRccBase + 0x08;
constexpr std::uint32_t kRccAhb1enr = kRccBase + 0x30;
constexpr std::uint32_t kRccApb1enr = kRccBase + 0x40;
constexpr std::uint32_t kRccApb2enr = kRccBase + 0x44;

// PWR, FLASH interface
constexpr std::uint32_t kPwrCr = 0x40007000u;
constexpr std::uint32_t kFlashAcr = 0x40023C00u;

// GPIOA (USART1 on PA9/PA10, AF7)
constexpr std::uint32_t kGpioaBase = 0x40020000u;
constexpr std::uint32_t kGpioModer = 0x00;
constexpr std::uint32_t kGpioAfrh = 0x24;

// USART1
constexpr std::uint32_t kUsart1Base = 0x40011000u;
constexpr std::uint32_t kUsartSr = 0x00;
constexpr std::uint32_t kUsartDr = 0x04;
constexpr std::uint32_t kUsartBrr = 0x08;
constexpr std::uint32_t kUsartCr1 = 0x0C;

// IWDG
constexpr std::uint32_t kIwdgKr = 0x40003000u;
constexpr std::uint32_t kIwdgPr = 0x40003004u;
constexpr std::uint32_t kIwdgRlr = 0x40003008u;
constexpr std::uint32_t kIwdgSr = 0x4000300Cu;

// TIM2 (instruction counting under QEMU -icount)
constexpr std::uint32_t kTim2Base = 0x40000000u;

}  // namespace ftskill::board
