// A SerialPort whose far end is two strings: `incoming` is what the port will read, `written` is
// what was written. write_limit caps the bytes accepted per write() call (to test partial writes).
#pragma once

#include <cstring>
#include <string>

#include "platform/serial_port.hpp"

namespace ftskill::test {

class FakeSerialPort final : public SerialPort {
 public:
  std::size_t write(const std::uint8_t* data, std::size_t len) override {
    const std::size_t n = len < write_limit ? len : write_limit;
    written.append(reinterpret_cast<const char*>(data), n);
    return n;
  }
  std::size_t read(std::uint8_t* out, std::size_t max) override {
    const std::size_t n = incoming.size() < max ? incoming.size() : max;
    std::memcpy(out, incoming.data(), n);
    incoming.erase(0, n);
    return n;
  }
  std::string incoming;
  std::string written;
  std::size_t write_limit = static_cast<std::size_t>(-1);
};

// Two SerialPorts joined back to back (a null-modem cable): what a writes, b reads.
class SerialPair {
 public:
  class End final : public SerialPort {
   public:
    std::size_t write(const std::uint8_t* data, std::size_t len) override {
      peer->inbox.append(reinterpret_cast<const char*>(data), len);
      return len;
    }
    std::size_t read(std::uint8_t* out, std::size_t max) override {
      const std::size_t n = inbox.size() < max ? inbox.size() : max;
      std::memcpy(out, inbox.data(), n);
      inbox.erase(0, n);
      return n;
    }
    End* peer = nullptr;
    std::string inbox;
  };
  SerialPair() {
    a.peer = &b;
    b.peer = &a;
  }
  End a, b;
};

}  // namespace ftskill::test
