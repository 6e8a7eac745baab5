#include "netft/netft.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ftskill::netft {

namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}

}  // namespace

std::array<std::uint8_t, kRequestBytes> encode_request(std::uint16_t command, std::uint32_t sample_count) {
  std::array<std::uint8_t, kRequestBytes> b{};
  put_u16(&b[0], kCommandHeader);
  put_u16(&b[2], command);
  put_u32(&b[4], sample_count);
  return b;
}

Record decode_record(const std::uint8_t* p) {
  Record r;
  r.rdt_sequence = get_u32(p);
  r.ft_sequence = get_u32(p + 4);
  r.status = get_u32(p + 8);
  for (int i = 0; i < 6; ++i) r.counts[i] = static_cast<std::int32_t>(get_u32(p + 12 + 4 * i));
  return r;
}

std::array<std::uint8_t, kRecordBytes> encode_record(const Record& r) {
  std::array<std::uint8_t, kRecordBytes> b{};
  put_u32(&b[0], r.rdt_sequence);
  put_u32(&b[4], r.ft_sequence);
  put_u32(&b[8], r.status);
  for (int i = 0; i < 6; ++i) put_u32(&b[12 + 4 * i], static_cast<std::uint32_t>(r.counts[i]));
  return b;
}

NetFtClient::NetFtClient(const Config& config, const Clock& clock) : config_(config), clock_(clock) {
  if (!(config.counts_per_force > 0.0) || !(config.counts_per_torque > 0.0)) {
    throw NetFtError("counts per force and per torque must be > 0");
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(config.port);
  const int rc = ::getaddrinfo(config.host.c_str(), port.c_str(), &hints, &res);
  if (rc != 0 || res == nullptr) throw NetFtError("cannot resolve Net F/T host '" + config.host + "': " + ::gai_strerror(rc));
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    ::freeaddrinfo(res);
    throw NetFtError(std::string("socket: ") + std::strerror(errno));
  }
  // connect(): only the sensor's datagrams are delivered, and send() needs no address.
  if (::connect(fd_, res->ai_addr, res->ai_addrlen) != 0) {
    const int e = errno;
    ::freeaddrinfo(res);
    ::close(fd_);
    throw NetFtError("connect to " + config.host + ":" + port + ": " + std::strerror(e));
  }
  ::freeaddrinfo(res);
  last_datagram_us_ = clock_.now_us();
  last_silence_report_us_ = last_datagram_us_;
}

NetFtClient::~NetFtClient() {
  if (fd_ >= 0) {
    const auto b = encode_request(kCmdStop, 0);
    (void)::send(fd_, b.data(), b.size(), 0);  // best effort: the sensor stops on its own otherwise
    ::close(fd_);
  }
}

void NetFtClient::send_request(std::uint16_t command, std::uint32_t count) {
  const auto b = encode_request(command, count);
  if (::send(fd_, b.data(), b.size(), 0) != static_cast<ssize_t>(b.size())) {
    throw NetFtError(std::string("send to Net F/T: ") + std::strerror(errno));
  }
}

void NetFtClient::start_streaming(std::uint32_t sample_count) {
  have_sequence_ = false;
  last_datagram_us_ = clock_.now_us();
  last_silence_report_us_ = last_datagram_us_;
  send_request(kCmdStartRealTime, sample_count);
}
void NetFtClient::stop_streaming() { send_request(kCmdStop, 0); }
void NetFtClient::set_bias() { send_request(kCmdSetBias, 0); }

void NetFtClient::accept_datagram(const std::uint8_t* data, std::size_t len) const {
  ++counters_.datagrams;
  last_datagram_us_ = clock_.now_us();
  if (len == 0 || len % kRecordBytes != 0) {
    ++counters_.malformed;
    return;
  }
  for (std::size_t off = 0; off < len; off += kRecordBytes) {
    const Record r = decode_record(data + off);
    if (have_sequence_) {
      const std::uint32_t delta = r.rdt_sequence - last_sequence_;
      if (delta == 0 || delta > 0x80000000u) {
        ++counters_.out_of_order;
        continue;
      }
      counters_.lost += delta - 1;
    }
    have_sequence_ = true;
    last_sequence_ = r.rdt_sequence;
    RawGaugeSample s;
    s.channels = 6;
    for (int i = 0; i < 6; ++i) s.counts[i] = r.counts[i];
    s.sequence = r.rdt_sequence;
    s.device_status = r.status == 0 ? 0 : static_cast<std::uint16_t>(kStatusError | (r.status & 0x7FFFu));
    if (r.status != 0) ++counters_.status_errors;
    s.timestamp_us = last_datagram_us_;
    pending_.push_back(s);
    ++counters_.records;
  }
}

void NetFtClient::drain_socket() const {
  std::uint8_t buf[1500];
  while (true) {
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0) return;  // EAGAIN: nothing queued; ECONNREFUSED (ICMP) surfaces as silence
    accept_datagram(buf, static_cast<std::size_t>(n));
  }
}

bool NetFtClient::silent() const {
  const std::uint64_t now = clock_.now_us();
  return now - last_datagram_us_ >= config_.silence_timeout_us &&
         now - last_silence_report_us_ >= config_.silence_timeout_us;
}

bool NetFtClient::data_ready() const {
  drain_socket();
  return !pending_.empty() || silent();
}

Status NetFtClient::read(RawGaugeSample& out) {
  drain_socket();
  if (!pending_.empty()) {
    out = pending_.front();
    pending_.pop_front();
    return Status::kOk;
  }
  if (silent()) {
    ++counters_.silences;
    last_silence_report_us_ = clock_.now_us();
    return Status::kTimeout;
  }
  return Status::kEmpty;
}

bool NetFtClient::wait(std::uint64_t timeout_us) {
  if (data_ready()) return true;
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>((timeout_us + 999) / 1000);
  (void)::poll(&p, 1, ms);
  return data_ready();
}

Wrench NetFtClient::to_wrench(const RawGaugeSample& s) const {
  Wrench w;
  w.fx = static_cast<float>(s.counts[0] / config_.counts_per_force);
  w.fy = static_cast<float>(s.counts[1] / config_.counts_per_force);
  w.fz = static_cast<float>(s.counts[2] / config_.counts_per_force);
  w.mx = static_cast<float>(s.counts[3] / config_.counts_per_torque);
  w.my = static_cast<float>(s.counts[4] / config_.counts_per_torque);
  w.mz = static_cast<float>(s.counts[5] / config_.counts_per_torque);
  w.timestamp_us = s.timestamp_us;
  return w;
}

}  // namespace ftskill::netft
