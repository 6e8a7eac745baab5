// drivers/stm32_spi1/stm32_spi1.cpp — see stm32_spi1.hpp.
#include "stm32_spi1/stm32_spi1.hpp"

#include "stm32f405_map/stm32f405_map.hpp"

namespace ftskill::stm32 {

namespace {
using namespace ftskill::stm32f405;

constexpr std::uint32_t kSrRxne = 1u << 0, kSrTxe = 1u << 1, kSrBsy = 1u << 7;
constexpr std::uint32_t kChipSelect = 1u << 4;  // PA4

void select() { reg(kGpioaBase + kGpioOdr) &= ~kChipSelect; }
void deselect() { reg(kGpioaBase + kGpioOdr) |= kChipSelect; }

bool wait(std::uint32_t flag) {
  for (std::uint32_t n = 0; n < Spi1::kPollLimit; ++n) {
    if ((reg(kSpi1Base + kSpiSr) & flag) != 0) return true;
  }
  return false;
}

}  // namespace

void Spi1::start() {
  reg(kRccAhb1enr) |= 1u << 0;   // GPIOA
  reg(kRccApb2enr) |= 1u << 12;  // SPI1
  volatile std::uint32_t& moder = reg(kGpioaBase + kGpioModer);
  moder = (moder & ~(0xFFu << 8)) | (0xA9u << 8);  // PA4 output, PA5..PA7 alternate function
  volatile std::uint32_t& afrl = reg(kGpioaBase + kGpioAfrl);
  afrl = (afrl & ~(0xFFFu << 20)) | (0x555u << 20);  // AF5
  deselect();
  reg(kSpi1Base + kSpiCr1) = (1u << 9) | (1u << 8) | (2u << 3) | (1u << 2) | (1u << 0);  // SSM SSI BR=/8 MSTR CPHA
  reg(kSpi1Base + kSpiCr1) |= 1u << 6;                                                   // SPE
}

Status Spi1::transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len) {
  select();
  Status s = Status::kOk;
  for (std::size_t i = 0; i < len && ok(s); ++i) {
    if (!wait(kSrTxe)) s = Status::kTimeout;
    if (ok(s)) reg(kSpi1Base + kSpiDr) = tx != nullptr ? tx[i] : 0u;
    if (ok(s) && !wait(kSrRxne)) s = Status::kTimeout;
    if (ok(s)) {
      const auto b = static_cast<std::uint8_t>(reg(kSpi1Base + kSpiDr) & 0xFFu);
      if (rx != nullptr) rx[i] = b;
    }
  }
  for (std::uint32_t n = 0; n < kPollLimit && (reg(kSpi1Base + kSpiSr) & kSrBsy) != 0; ++n) {
  }
  deselect();
  return s;
}

}  // namespace ftskill::stm32
