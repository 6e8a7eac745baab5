#include "canio/serial.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ftskill::canio {
namespace {

std::runtime_error os_error(const std::string& what) { return std::runtime_error(what + ": " + std::strerror(errno)); }

void make_raw(int fd) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return;  // not a tty (a FIFO in tests): nothing to set
  ::cfmakeraw(&t);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::tcsetattr(fd, TCSANOW, &t);
}

speed_t speed_of(std::uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default: throw std::invalid_argument("serial: unsupported baud rate " + std::to_string(baud));
  }
}

std::size_t write_fd(int fd, const std::uint8_t* data, std::size_t len) {
  const ssize_t n = ::write(fd, data, len);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}
std::size_t read_fd(int fd, std::uint8_t* out, std::size_t max) {
  const ssize_t n = ::read(fd, out, max);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace

TtySerialPort::TtySerialPort(const std::string& path, std::uint32_t baud) : path_(path) {
  const speed_t speed = speed_of(baud);
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw os_error("slcan: cannot open serial device " + path);
  make_raw(fd_);
  termios t{};
  if (::tcgetattr(fd_, &t) == 0) {
    ::cfsetispeed(&t, speed);
    ::cfsetospeed(&t, speed);
    ::tcsetattr(fd_, TCSANOW, &t);
  }
}

TtySerialPort::~TtySerialPort() {
  if (fd_ >= 0) ::close(fd_);
}
std::size_t TtySerialPort::write(const std::uint8_t* data, std::size_t len) { return write_fd(fd_, data, len); }
std::size_t TtySerialPort::read(std::uint8_t* out, std::size_t max) { return read_fd(fd_, out, max); }

PtyEndpoint::PtyEndpoint() {
  char name[128] = {};
  if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0) throw os_error("pty: openpty failed");
  slave_path_ = name;
  make_raw(slave_);
  make_raw(master_);
  const int flags = ::fcntl(master_, F_GETFL);
  ::fcntl(master_, F_SETFL, flags | O_NONBLOCK);
  ::fcntl(master_, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave_, F_SETFD, FD_CLOEXEC);
}

PtyEndpoint::~PtyEndpoint() {
  if (!link_.empty()) ::unlink(link_.c_str());
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

std::size_t PtyEndpoint::write(const std::uint8_t* data, std::size_t len) { return write_fd(master_, data, len); }
std::size_t PtyEndpoint::read(std::uint8_t* out, std::size_t max) { return read_fd(master_, out, max); }

void PtyEndpoint::link_to(const std::string& path) {
  ::unlink(path.c_str());
  if (::symlink(slave_path_.c_str(), path.c_str()) != 0) throw os_error("pty: cannot create link " + path);
  link_ = path;
}

}  // namespace ftskill::canio
