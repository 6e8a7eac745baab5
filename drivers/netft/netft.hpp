// drivers/netft/netft.hpp — ATI Net F/T over RDT (Raw Data Transfer, UDP port 49152) as an
// FtFrontEnd. Host only.
//
// Protocol (ATI Net F/T manual, RDT interface): the client sends an 8-byte request, all fields
// big-endian (network order):
//   uint16 command_header = 0x1234, uint16 command, uint32 sample_count (0 = until stopped)
// commands: 0x0000 stop, 0x0002 start real-time streaming, 0x0003 start buffered streaming,
// 0x0042 set software bias. The sensor answers with records of 36 bytes, big-endian:
//   uint32 rdt_sequence, uint32 ft_sequence, uint32 status, int32 Fx, Fy, Fz, Tx, Ty, Tz
// (buffered mode packs several records into one datagram). Counts become N and N·m by dividing
// by the counts per force and per torque of the sensor's configuration (its web page / XML),
// i.e. the pipeline's calibration is ft::diagonal_calibration(counts_per_force, counts_per_torque).
//
// read() delivers one record at a time as a RawGaugeSample: counts = the six counts,
// sequence = rdt_sequence, device_status = 0 when status is 0, else kStatusError | (status & 0x7FFF)
// (put kStatusError in HealthConfig::device_status_fault_mask), timestamp = the injected clock at
// receipt. Sequence checks: a gap counts lost records; a sequence at or below the last one is out
// of order (counted and dropped). A datagram whose size is not a multiple of 36 is malformed
// (counted, dropped). No datagram for `silence_timeout_us` makes data_ready() true and read()
// return kTimeout, once per silence period ("silent sensor").
// Errors: construction throws NetFtError (bad host, socket failure). Thread model: one thread.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>

#include "platform/clock.hpp"
#include "platform/ft_front_end.hpp"
#include "platform/wrench.hpp"

namespace ftskill::netft {

constexpr std::uint16_t kDefaultPort = 49152;
constexpr std::uint16_t kCommandHeader = 0x1234;
constexpr std::uint16_t kCmdStop = 0x0000;
constexpr std::uint16_t kCmdStartRealTime = 0x0002;
constexpr std::uint16_t kCmdStartBuffered = 0x0003;
constexpr std::uint16_t kCmdSetBias = 0x0042;
constexpr std::size_t kRequestBytes = 8;
constexpr std::size_t kRecordBytes = 36;
constexpr std::uint16_t kStatusError = 0x8000;

class NetFtError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Record {
  std::uint32_t rdt_sequence = 0;
  std::uint32_t ft_sequence = 0;
  std::uint32_t status = 0;
  std::int32_t counts[6] = {};
};

// The request bytes, big-endian: header, command, sample count.
std::array<std::uint8_t, kRequestBytes> encode_request(std::uint16_t command, std::uint32_t sample_count);
// One 36-byte record (p must hold kRecordBytes).
Record decode_record(const std::uint8_t* p);
// The inverse, for tests and fake servers.
std::array<std::uint8_t, kRecordBytes> encode_record(const Record& r);

struct Config {
  std::string host;                    // IPv4 address or name
  std::uint16_t port = kDefaultPort;
  double counts_per_force = 1000000.0;   // from the sensor's configuration
  double counts_per_torque = 1000000.0;  // per N·m
  std::uint64_t silence_timeout_us = 100000;
};

struct Counters {
  std::uint64_t datagrams = 0;
  std::uint64_t records = 0;       // accepted
  std::uint64_t lost = 0;          // records missing from rdt_sequence gaps
  std::uint64_t out_of_order = 0;  // dropped
  std::uint64_t malformed = 0;     // datagrams dropped
  std::uint64_t status_errors = 0; // records with status != 0
  std::uint64_t silences = 0;      // kTimeout reports
};

class NetFtClient final : public FtFrontEnd {
 public:
  NetFtClient(const Config& config, const Clock& clock);
  ~NetFtClient();
  NetFtClient(const NetFtClient&) = delete;
  NetFtClient& operator=(const NetFtClient&) = delete;

  void start_streaming(std::uint32_t sample_count = 0);  // real-time streaming; throws NetFtError on send failure
  void stop_streaming();
  void set_bias();
  // Block up to timeout_us for a record or a silence report; true when data_ready().
  bool wait(std::uint64_t timeout_us);

  bool data_ready() const override;
  Status read(RawGaugeSample& out) override;

  // Counts to SI with the configured counts per unit.
  Wrench to_wrench(const RawGaugeSample& s) const;
  const Counters& counters() const { return counters_; }
  const Config& config() const { return config_; }

 private:
  void send_request(std::uint16_t command, std::uint32_t count);
  void drain_socket() const;  // move queued datagrams into pending_ (logically const: a cache)
  void accept_datagram(const std::uint8_t* data, std::size_t len) const;
  bool silent() const;

  Config config_;
  const Clock& clock_;
  int fd_ = -1;
  mutable std::deque<RawGaugeSample> pending_;
  mutable Counters counters_{};
  mutable bool have_sequence_ = false;
  mutable std::uint32_t last_sequence_ = 0;
  mutable std::uint64_t last_datagram_us_ = 0;
  std::uint64_t last_silence_report_us_ = 0;
};

}  // namespace ftskill::netft
