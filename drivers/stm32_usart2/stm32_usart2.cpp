// drivers/stm32_usart2/stm32_usart2.cpp — see stm32_usart2.hpp.
#include "stm32_usart2/stm32_usart2.hpp"

#include "stm32f405_map/stm32f405_map.hpp"

namespace ftskill::stm32 {

namespace {
using namespace ftskill::stm32f405;
constexpr std::uint32_t kNvicBit = 1u << (kIrqUsart2 - 32);  // in ISER1 / ICER1 / ICPR1
}  // namespace

void Usart2::start(std::uint32_t pclk_hz) {
  reg(kRccAhb1enr) |= 1u << 0;   // GPIOA
  reg(kRccApb1enr) |= 1u << 17;  // USART2
  volatile std::uint32_t& moder = reg(kGpioaBase + kGpioModer);
  moder = (moder & ~(0xFu << 4)) | (0xAu << 4);  // PA2, PA3 alternate function
  volatile std::uint32_t& afrl = reg(kGpioaBase + kGpioAfrl);
  afrl = (afrl & ~(0xFFu << 8)) | (0x77u << 8);  // AF7
  reg(kUsart2Base + kUsartBrr) = (pclk_hz + kBaud / 2) / kBaud;
  reg(kUsart2Base + kUsartCr1) = kUsartCr1Enable;
}

std::size_t Usart2::write(const std::uint8_t* data, std::size_t len) {
  std::size_t n = 0;
  while (n < len && (reg(kUsart2Base + kUsartSr) & kUsartSrTxe) != 0) reg(kUsart2Base + kUsartDr) = data[n++];
  return n;
}

std::size_t Usart2::read(std::uint8_t* out, std::size_t max) {
  std::size_t n = 0;
  while (n < max && (reg(kUsart2Base + kUsartSr) & kUsartSrRxne) != 0) {
    out[n++] = static_cast<std::uint8_t>(reg(kUsart2Base + kUsartDr) & 0xFFu);
  }
  return n;
}

bool Usart2::arm_receive_wakeup() {
  reg(kNvicIcpr1) = kNvicBit;
  reg(kUsart2Base + kUsartCr1) |= kUsartCr1Rxneie;
  reg(kNvicIser1) = kNvicBit;
  return (reg(kUsart2Base + kUsartSr) & kUsartSrRxne) != 0;
}

void Usart2::on_interrupt() {
  reg(kUsart2Base + kUsartCr1) &= ~kUsartCr1Rxneie;
  reg(kNvicIcer1) = kNvicBit;
}

}  // namespace ftskill::stm32
