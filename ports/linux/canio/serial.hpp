// ports/linux/canio/serial.hpp — host SerialPorts: a tty/pty device, and a pty pair we create.
//
//   TtySerialPort(path, baud)  opens a serial device (a USB SLCAN adapter, the slave end of a
//                              pty) non-blocking, raw 8N1, at baud when it is a real tty.
//   PtyEndpoint                openpty(): we own the master (a SerialPort); slave_path() is the
//                              device another program opens (python-can's slcan interface, a
//                              terminal, QEMU's -serial). link_to(path) adds a stable symlink.
// Both never block: write() returns how many bytes the kernel took, read() what had arrived.
// Errors throw std::runtime_error naming the device and errno text.
#pragma once

#include <cstdint>
#include <string>

#include "platform/serial_port.hpp"

namespace ftskill::canio {

class TtySerialPort final : public SerialPort {
 public:
  explicit TtySerialPort(const std::string& path, std::uint32_t baud = 115200);
  ~TtySerialPort();
  TtySerialPort(const TtySerialPort&) = delete;
  TtySerialPort& operator=(const TtySerialPort&) = delete;
  std::size_t write(const std::uint8_t* data, std::size_t len) override;
  std::size_t read(std::uint8_t* out, std::size_t max) override;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::string path_;
};

class PtyEndpoint final : public SerialPort {
 public:
  PtyEndpoint();
  ~PtyEndpoint();
  PtyEndpoint(const PtyEndpoint&) = delete;
  PtyEndpoint& operator=(const PtyEndpoint&) = delete;
  std::size_t write(const std::uint8_t* data, std::size_t len) override;
  std::size_t read(std::uint8_t* out, std::size_t max) override;
  const std::string& slave_path() const { return slave_path_; }
  // Creates (replacing) a symlink at path pointing to the slave; removed again on destruction.
  void link_to(const std::string& path);
  int fd() const { return master_; }

 private:
  int master_ = -1;
  int slave_ = -1;  // kept open so the pty survives the other side closing and reopening
  std::string slave_path_;
  std::string link_;
};

}  // namespace ftskill::canio
