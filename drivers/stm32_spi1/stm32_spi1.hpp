// drivers/stm32_spi1/stm32_spi1.hpp — SPI1 of the STM32F405 as a platform SpiBus: master, mode 1
// (CPOL 0, CPHA 1), 8-bit frames, MSB first, APB2 / 8 (10.5 MHz at 84 MHz: a 24-byte ADS131M06
// frame takes about 20 us), on PA5 SCK, PA6 MISO, PA7 MOSI (AF5), with a software chip select on
// PA4 (a GPIO output, high between transfers). The board image's F/T front end
// (drivers/ads131m06) talks through it.
//
// Integration: one instance; start() once at boot, before the first transfer.
// Thread model: one caller (the main loop); not reentrant.
// Cost: transfer() polls TXE and RXNE per byte, each wait bounded by kPollLimit status reads, then
// BSY (also bounded): O(len) at the bus rate, never longer than len x 2 x kPollLimit polls.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/spi_bus.hpp"

namespace ftskill::stm32 {

class Spi1 final : public SpiBus {
 public:
  static constexpr std::uint32_t kPollLimit = 10000;  // status reads a byte may wait, per flag

  // Clocks GPIOA and SPI1, PA4 output (deselected), PA5..PA7 AF5, then enables the SPI in the
  // mode above. No error case.
  void start();

  // Selects (PA4 low), exchanges len bytes (tx nullptr: sends zeros; rx nullptr: discards what
  // arrives), waits for the bus to go idle and deselects. kOk, or kTimeout when TXE or RXNE did
  // not come within kPollLimit reads (the rest of the transfer is skipped, the chip deselected).
  Status transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len) override;
};

}  // namespace ftskill::stm32
