#include "socketcan/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ftskill::socketcan {

std::string explain_socket_failure(int e) {
  std::string m = "socketcan: cannot create a CAN socket: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: ";
  m += std::strerror(e);
  if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT) {
    m += ". This kernel has no AF_CAN (SocketCAN) support. Load it with `modprobe can_raw` (and "
         "`modprobe vcan` for a virtual bus) where the kernel ships the modules, or use another "
         "transport: --can slcan:DEVICE (a serial SLCAN adapter or pty) or --can sim (the "
         "in-process bus)";
  }
  return m;
}

bool kernel_has_af_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

SocketCanBus::SocketCanBus(const std::string& interface) : interface_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw SocketCanError("socketcan: interface name '" + interface + "' must be 1.." +
                             std::to_string(IFNAMSIZ - 1) + " characters",
                         EINVAL);
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) throw SocketCanError(explain_socket_failure(errno), errno);
  auto fail = [this](const std::string& what) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw SocketCanError("socketcan: " + interface_ + ": " + what + ": " + std::strerror(e), e);
  };
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface.c_str(), interface.size());
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) fail("no such CAN interface (see `ip link`)");
  const can_err_mask_t errors = CAN_ERR_MASK;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) < 0) fail("error filter");
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) < 0) fail("kernel timestamps");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) fail("bind");
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

CanSendResult SocketCanBus::send(const CanFrame& frame) {
  if (!frame.valid()) {
    ++counters_.tx_dropped;
    return CanSendResult::kError;
  }
  can_frame f{};
  f.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u) | (frame.remote ? CAN_RTR_FLAG : 0u);
  f.can_dlc = frame.dlc;
  if (!frame.remote) std::memcpy(f.data, frame.data, frame.dlc);
  const ssize_t n = ::write(fd_, &f, sizeof f);
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++counters_.tx_frames;
    return CanSendResult::kSent;
  }
  ++counters_.tx_dropped;
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) return CanSendResult::kQueueFull;
  if (n < 0 && errno == ENETDOWN) return CanSendResult::kBusOff;
  return CanSendResult::kError;
}

bool SocketCanBus::receive(CanRxFrame& out) {
  for (;;) {
    can_frame f{};
    iovec iov{&f, sizeof f};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) return false;  // EAGAIN: nothing waiting (other errors: nothing we can deliver)
    if (n != static_cast<ssize_t>(sizeof f)) {
      ++counters_.rx_malformed;
      continue;
    }
    if (f.can_id & CAN_ERR_FLAG) {
      ++counters_.bus_errors;
      if ((f.can_id & CAN_ERR_BUSOFF) && !bus_off_) {
        bus_off_ = true;
        ++counters_.bus_off_events;
      }
      if (f.can_id & CAN_ERR_RESTARTED) bus_off_ = false;
      continue;
    }
    std::uint64_t ts = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
        timeval tv;
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        ts = static_cast<std::uint64_t>(tv.tv_sec) * 1000000u + static_cast<std::uint64_t>(tv.tv_usec);
      }
    }
    CanRxFrame rx;
    rx.frame.extended = (f.can_id & CAN_EFF_FLAG) != 0;
    rx.frame.remote = (f.can_id & CAN_RTR_FLAG) != 0;
    rx.frame.id = f.can_id & (rx.frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    rx.frame.dlc = f.can_dlc > 8 ? 8 : f.can_dlc;
    if (!rx.frame.remote) std::memcpy(rx.frame.data, f.data, rx.frame.dlc);
    rx.timestamp_us = ts;
    out = rx;
    ++counters_.rx_frames;
    bus_off_ = false;  // a frame arrived: the controller takes part in the bus again
    return true;
  }
}

}  // namespace ftskill::socketcan
