// platform/spi_bus.hpp — a full-duplex SPI master with one chip select per device instance.
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/status.hpp"

namespace ftskill {

class SpiBus {
 public:
  // Assert chip select, clock len bytes out of tx while clocking len bytes into rx, release chip
  // select. tx and rx may not alias; either may be null (zeros sent / input dropped).
  // Bounded: len bytes at the configured SCLK. Returns kTimeout or kIoError on bus failure.
  virtual Status transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len) = 0;

 protected:
  ~SpiBus() = default;
};

}  // namespace ftskill
