// platform/serial_port.hpp — a byte stream (UART, pty, console). Non-blocking on both sides.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ftskill {

class SerialPort {
 public:
  // Write up to len bytes; returns how many were accepted (0 when the transmit path is full).
  virtual std::size_t write(const std::uint8_t* data, std::size_t len) = 0;
  // Read up to max bytes that have arrived; returns how many were copied (0 when none).
  virtual std::size_t read(std::uint8_t* out, std::size_t max) = 0;

 protected:
  ~SerialPort() = default;
};

}  // namespace ftskill
