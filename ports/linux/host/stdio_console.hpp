// ports/linux/host/stdio_console.hpp — a SerialPort on a C stdio stream (the board's console).
#pragma once

#include <cstdio>

#include "platform/serial_port.hpp"

namespace ftskill::host {

class StdioConsole final : public SerialPort {
 public:
  explicit StdioConsole(std::FILE* out) : out_(out) {}
  std::size_t write(const std::uint8_t* data, std::size_t len) override { return std::fwrite(data, 1, len, out_); }
  std::size_t read(std::uint8_t*, std::size_t) override { return 0; }

 private:
  std::FILE* out_;
};

}  // namespace ftskill::host
