// drivers/netft against a fake Net F/T server on 127.0.0.1 inside the test (an ephemeral UDP
// port, driven from the test thread, every wait bounded by poll timeouts): request byte layout,
// record decoding, lost / out-of-order / malformed datagrams, status errors, a silent sensor.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "ft/acquisition.hpp"
#include "netft/netft.hpp"
#include "platform/clock.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::netft;

namespace {

class SteadyClock final : public Clock {
 public:
  std::uint64_t now_us() const override {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
  }
};

// The sensor's side: a UDP socket on 127.0.0.1 that answers from where the request came.
class FakeNetFtServer {
 public:
  FakeNetFtServer() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    CHECK_EQUAL(0, ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a));
    socklen_t len = sizeof a;
    CHECK_EQUAL(0, ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len));
    port_ = ntohs(a.sin_port);
  }
  ~FakeNetFtServer() { ::close(fd_); }
  std::uint16_t port() const { return port_; }

  // The next request, or an empty vector after 1 s.
  std::vector<std::uint8_t> receive_request() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) return {};
    std::vector<std::uint8_t> buf(64);
    socklen_t len = sizeof peer_;
    const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&peer_), &len);
    buf.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return buf;
  }
  void send_bytes(const std::uint8_t* data, std::size_t n) {
    CHECK_EQUAL(static_cast<ssize_t>(n), ::sendto(fd_, data, n, 0, reinterpret_cast<sockaddr*>(&peer_), sizeof peer_));
  }
  void send_records(const std::vector<Record>& records) {
    std::vector<std::uint8_t> d;
    for (const Record& r : records) {
      const auto b = encode_record(r);
      d.insert(d.end(), b.begin(), b.end());
    }
    send_bytes(d.data(), d.size());
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  sockaddr_in peer_{};
};

Record record(std::uint32_t seq, std::int32_t fz_counts, std::uint32_t status = 0) {
  Record r;
  r.rdt_sequence = seq;
  r.ft_sequence = seq * 10;
  r.status = status;
  r.counts[2] = fz_counts;
  r.counts[5] = -static_cast<std::int32_t>(seq);
  return r;
}

// Read until `n` samples came or 1 s passed.
std::vector<RawGaugeSample> read_samples(NetFtClient& c, std::size_t n) {
  std::vector<RawGaugeSample> out;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (out.size() < n && std::chrono::steady_clock::now() < end) {
    if (!c.wait(20000)) continue;
    RawGaugeSample s;
    if (c.read(s) == Status::kOk) out.push_back(s);
  }
  return out;
}

}  // namespace

TEST_GROUP(NetFt) {
  SteadyClock clock;
};

TEST(NetFt, RequestIsEightBytesBigEndianHeaderCommandAndCount) {
  // The sample count is a full 32-bit big-endian field at bytes 4..7 (not a 16-bit field, not
  // little-endian, not at bytes 2..5).
  const auto b = encode_request(kCmdStartRealTime, 0x01020304u);
  const std::array<std::uint8_t, 8> expected{0x12, 0x34, 0x00, 0x02, 0x01, 0x02, 0x03, 0x04};
  CHECK_TRUE(b == expected);
  const auto stop = encode_request(kCmdStop, 0);
  const std::array<std::uint8_t, 8> expected_stop{0x12, 0x34, 0x00, 0x00, 0, 0, 0, 0};
  CHECK_TRUE(stop == expected_stop);
  const auto count = encode_request(kCmdStartBuffered, 1000);
  CHECK_EQUAL(0x03, count[3]);
  CHECK_EQUAL(0x03, count[6]);  // 1000 = 0x000003E8
  CHECK_EQUAL(0xE8, count[7]);
}

TEST(NetFt, RecordDecodesBigEndianFieldsAndSignedCounts) {
  std::uint8_t raw[36] = {0, 0, 0, 7,  0, 0, 1, 0,  0, 0, 0, 0,
                          0xFF, 0xFF, 0xFF, 0xFF,  0, 0x0F, 0x42, 0x40,  0x80, 0, 0, 0,
                          0, 0, 0, 1,  0, 0, 0, 2,  0x7F, 0xFF, 0xFF, 0xFF};
  const Record r = decode_record(raw);
  CHECK_EQUAL(7u, r.rdt_sequence);
  CHECK_EQUAL(256u, r.ft_sequence);
  CHECK_EQUAL(-1, r.counts[0]);
  CHECK_EQUAL(1000000, r.counts[1]);
  CHECK_EQUAL(INT32_MIN, r.counts[2]);
  CHECK_EQUAL(INT32_MAX, r.counts[5]);
  CHECK_TRUE(encode_record(r) == (std::array<std::uint8_t, 36>{0, 0, 0, 7, 0, 0, 1, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0x0F, 0x42, 0x40,
                                                                0x80, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0x7F, 0xFF, 0xFF, 0xFF}));
}

TEST(NetFt, StreamsFromAFakeServerAndDetectsLostAndOutOfOrderPackets) {
  FakeNetFtServer server;
  Config cfg;
  cfg.host = "127.0.0.1";
  cfg.port = server.port();
  cfg.counts_per_force = 1000000.0;
  cfg.counts_per_torque = 1000.0;
  NetFtClient client(cfg, clock);
  client.start_streaming(0);
  const std::vector<std::uint8_t> req = server.receive_request();
  const std::vector<std::uint8_t> expected{0x12, 0x34, 0x00, 0x02, 0, 0, 0, 0};
  CHECK_TRUE(req == expected);

  server.send_records({record(1, 1000000)});
  server.send_records({record(2, 2000000)});
  server.send_records({record(5, 5000000)});                  // 3 and 4 lost
  server.send_records({record(4, 4000000)});                  // late: out of order, dropped
  server.send_records({record(6, 6000000, 0x80000001u), record(7, 7000000)});  // buffered: two in one
  const std::uint8_t junk[20] = {1, 2, 3};
  server.send_bytes(junk, sizeof junk);                       // not a multiple of 36
  const std::vector<RawGaugeSample> s = read_samples(client, 5);
  CHECK_EQUAL(5u, s.size());
  CHECK_EQUAL(1u, s[0].sequence);
  CHECK_EQUAL(5u, s[2].sequence);
  CHECK_EQUAL(7u, s[4].sequence);
  CHECK_EQUAL(6, s[0].channels);
  DOUBLES_EQUAL(2.0, client.to_wrench(s[1]).fz, 1e-6);
  DOUBLES_EQUAL(-0.002, client.to_wrench(s[1]).mz, 1e-9);
  CHECK_EQUAL(0, s[0].device_status);
  CHECK_EQUAL(kStatusError | 0x0001, s[3].device_status);
  // The junk datagram is the last one sent: wait for it to be counted.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (client.counters().malformed == 0 && std::chrono::steady_clock::now() < end) (void)client.wait(10000);
  CHECK_EQUAL(2u, client.counters().lost);
  CHECK_EQUAL(1u, client.counters().out_of_order);
  CHECK_EQUAL(1u, client.counters().malformed);
  CHECK_EQUAL(1u, client.counters().status_errors);
  CHECK_EQUAL(5u, client.counters().records);
}

TEST(NetFt, SilentSensorReadsAsTimeoutOncePerSilence) {
  FakeNetFtServer server;
  Config cfg;
  cfg.host = "127.0.0.1";
  cfg.port = server.port();
  cfg.silence_timeout_us = 50000;
  NetFtClient client(cfg, clock);
  client.start_streaming(0);
  CHECK_EQUAL(8u, server.receive_request().size());
  server.send_records({record(1, 0)});
  CHECK_EQUAL(1u, read_samples(client, 1).size());
  RawGaugeSample s;
  CHECK_TRUE(client.read(s) == Status::kEmpty);
  // Nothing more comes: within the bound, data_ready() turns true and read() reports the timeout.
  CHECK_TRUE(client.wait(200000) || client.wait(200000));
  CHECK_TRUE(client.read(s) == Status::kTimeout);
  CHECK_TRUE(client.read(s) == Status::kEmpty);  // once per silence period
  CHECK_EQUAL(1u, client.counters().silences);
}

TEST(NetFt, BiasAndStopSendTheirCommands) {
  FakeNetFtServer server;
  Config cfg;
  cfg.host = "127.0.0.1";
  cfg.port = server.port();
  NetFtClient client(cfg, clock);
  client.set_bias();
  CHECK_TRUE(server.receive_request() == (std::vector<std::uint8_t>{0x12, 0x34, 0x00, 0x42, 0, 0, 0, 0}));
  client.stop_streaming();
  CHECK_TRUE(server.receive_request() == (std::vector<std::uint8_t>{0x12, 0x34, 0x00, 0x00, 0, 0, 0, 0}));
}

TEST(NetFt, BadHostIsAClearError) {
  Config cfg;
  cfg.host = "no-such-host.invalid";
  try {
    NetFtClient client(cfg, clock);
    FAIL("constructed");
  } catch (const NetFtError& e) {
    STRCMP_CONTAINS("no-such-host.invalid", e.what());
  }
}

TEST(NetFt, FeedsThePipelineWithDeviceStatusFaults) {
  FakeNetFtServer server;
  Config cfg;
  cfg.host = "127.0.0.1";
  cfg.port = server.port();
  NetFtClient client(cfg, clock);
  ft::FtPipeline pipeline;
  ft::FtConfig fc;
  fc.calibration = ft::diagonal_calibration(1000000.0f, 1000000.0f);
  fc.tare.at_startup = false;
  fc.health.stuck_window = 0;
  fc.health.count_min = INT32_MIN;
  fc.health.count_max = INT32_MAX;
  fc.overload.rail_low = INT32_MIN;
  fc.overload.rail_high = INT32_MAX;
  fc.health.device_status_fault_mask = kStatusError;
  CHECK_TRUE(ok(pipeline.configure(fc)));
  client.start_streaming(0);
  (void)server.receive_request();
  server.send_records({record(1, 3000000), record(2, 0, 0x40000000u)});
  ft::FtAcquisition acq(client, clock, pipeline);
  std::vector<ft::FtOutput> outs;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (outs.size() < 2 && std::chrono::steady_clock::now() < end) {
    (void)client.wait(10000);
    const std::uint32_t before = acq.counters().outputs;
    acq.step();
    if (acq.counters().outputs != before) outs.push_back(acq.latest());
  }
  CHECK_EQUAL(2u, outs.size());
  CHECK_TRUE(outs[0].valid);
  DOUBLES_EQUAL(3.0, outs[0].wrench.fz, 1e-4);
  CHECK_TRUE(outs[1].fault == ft::FtFault::kDeviceStatus);
}
