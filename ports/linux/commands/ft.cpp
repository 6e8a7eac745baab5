// `ftskill ft`: the board's F/T acquisition pipeline (firmware/ft, the same code as the board
// image) over a recorded trace or a live ATI Net F/T. A contract: keep names, options and the
// output format stable (docs/ft-pipeline.md).
//
//   ftskill ft (--input FILE.csv | --netft HOST [--netft-port N] [--samples N]
//               [--counts-per-force X] [--counts-per-torque Y] [--netft-timeout-ms MS])
//              [--config FILE.toml] [--rate HZ] [--timeout-ms MS] [--output FILE] [--json FILE] [--quiet]
// Input: drivers/ft_replay's CSV (raw gauge counts "timestamp_us,g0..g5[,g6,g7]" or wrenches
// "timestamp_us,fx,fy,fz,mx,my,mz"), or Net F/T records (counts per force/torque -> a diagonal
// calibration). --config: the pipeline's TOML configuration (drivers/ft_config/ft_config.hpp);
// --rate overrides its sample_rate_hz. A gap between two trace timestamps longer than
// --timeout-ms is reported as a data_ready_timeout row before the late sample.
// Output CSV (stdout or --output), one row a sample:
//   timestamp_us,fx,fy,fz,mx,my,mz,nfx,nfy,nfz,nmx,nmy,nmz,merit,valid,fault
// wrench in the tool frame (N, N·m, 6 decimals), the normalised vector in [0,1] (0.5 = zero, 6
// decimals: exactly the Unorm the classifiers get), merit F (seed 000 Eq. 2), valid 0/1, the
// fault name (firmware/ft to_string(FtFault)). A summary goes to stderr (unless --quiet), and
// with --json FILE: {"samples", "valid", "faulted", "faults": {name: count}, "tares", ...}.
// Exit codes: 0 ok; 2 bad option; 3 bad trace/config (message "FILE:LINE:COLUMN: what") or a
// configuration the pipeline refuses (names the stage); 4 output not writable or Net F/T silent.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ft/pipeline.hpp"
#include "ft_config/ft_config.hpp"
#include "ft_replay/ft_replay.hpp"
#include "host/exit_code.hpp"
#include "host/host_clock.hpp"
#include "netft/netft.hpp"

namespace {

using ftskill::host::CommandError;
namespace ft = ftskill::ft;

struct FtOptions {
  std::string input;
  std::string netft_host;
  int netft_port = ftskill::netft::kDefaultPort;
  long samples = 1000;
  double counts_per_force = 1000000.0;
  double counts_per_torque = 1000000.0;
  int netft_timeout_ms = 100;
  std::string config;
  double rate_hz = 0.0;
  double timeout_ms = 5.0;
  std::string output;
  std::string json;
  bool quiet = false;
};

class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {
    out_ << "timestamp_us,fx,fy,fz,mx,my,mz,nfx,nfy,nfz,nmx,nmy,nmz,merit,valid,fault\n";
  }
  void row(const ft::FtOutput& o) {
    char line[512];
    const ftskill::Wrench& w = o.wrench;
    const int n = std::snprintf(line, sizeof line,
                                "%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%s\n",
                                static_cast<unsigned long long>(w.timestamp_us), w.fx, w.fy, w.fz, w.mx, w.my, w.mz,
                                ftskill::unorm_to_float(o.normalised[0]), ftskill::unorm_to_float(o.normalised[1]),
                                ftskill::unorm_to_float(o.normalised[2]), ftskill::unorm_to_float(o.normalised[3]),
                                ftskill::unorm_to_float(o.normalised[4]), ftskill::unorm_to_float(o.normalised[5]),
                                o.merit, o.valid ? 1 : 0, ft::to_string(o.fault));
    out_.write(line, n);
  }

 private:
  std::ostream& out_;
};

void configure_or_throw(ft::FtPipeline& p, const ft::FtConfig& c, const std::string& source) {
  if (ok(p.configure(c))) return;
  std::string why = ft::to_string(p.config_error());
  if (p.config_error() == ft::FtConfigError::kCalibration) why += ": " + std::string(ft::to_string(p.calibration_check()));
  else why += ": a value is out of range (docs/ft-pipeline.md lists each stage's limits)";
  throw CommandError(ftskill::host::kExitBadInput, source + ": configuration refused by the pipeline: " + why);
}

void write_summary(const FtOptions& o, const ft::FtPipeline& p) {
  const ft::FtCounters& c = p.counters();
  nlohmann::json j;
  j["samples"] = c.samples;
  j["valid"] = c.valid;
  j["faulted"] = c.faulted_samples;
  j["tares"] = c.tares;
  j["tare_refusals"] = c.tare_refusals;
  j["drift_warnings"] = c.drift_warnings;
  j["retares"] = c.retares;
  j["faults"] = nlohmann::json::object();
  std::string faults;
  for (int f = 1; f < ft::kFaultCodeCount; ++f) {
    const char* name = ft::to_string(static_cast<ft::FtFault>(f));
    j["faults"][name] = c.faults[f];
    if (c.faults[f] != 0) faults += std::string(" ") + name + "=" + std::to_string(c.faults[f]);
  }
  if (!o.quiet) {
    std::fprintf(stderr, "ftskill ft: %u samples, %u valid, %u faulted%s%s\n", c.samples, c.valid, c.faulted_samples,
                 faults.empty() ? "" : ":", faults.c_str());
  }
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw CommandError(ftskill::host::kExitIoError, "--json: cannot write " + o.json);
    out << j.dump(2) << "\n";
  }
}

void run_trace(const FtOptions& o, const ftskill::ft_replay::Trace& trace, ft::FtPipeline& p, CsvWriter& csv) {
  const auto timeout_us = static_cast<std::uint64_t>(o.timeout_ms * 1000.0);
  bool first = true;
  std::uint64_t last_t = 0;
  for (const auto& r : trace.records) {
    const std::uint64_t t = trace.kind == ftskill::ft_replay::TraceKind::kCounts ? r.counts.timestamp_us : r.wrench.timestamp_us;
    if (!first && t - last_t > timeout_us) csv.row(p.report_fault(ft::FtFault::kDataReadyTimeout, last_t + timeout_us));
    first = false;
    last_t = t;
    csv.row(trace.kind == ftskill::ft_replay::TraceKind::kCounts ? p.process(r.counts) : p.process_wrench(r.wrench));
  }
}

void run_netft(const FtOptions& o, ft::FtPipeline& p, CsvWriter& csv) {
  ftskill::host::MonotonicClock clock;
  ftskill::netft::Config nc;
  nc.host = o.netft_host;
  nc.port = static_cast<std::uint16_t>(o.netft_port);
  nc.counts_per_force = o.counts_per_force;
  nc.counts_per_torque = o.counts_per_torque;
  nc.silence_timeout_us = static_cast<std::uint64_t>(o.netft_timeout_ms) * 1000u;
  std::optional<ftskill::netft::NetFtClient> client;
  try {
    client.emplace(nc, clock);
    client->start_streaming(static_cast<std::uint32_t>(o.samples));
  } catch (const ftskill::netft::NetFtError& e) {
    throw CommandError(ftskill::host::kExitIoError, std::string("--netft: ") + e.what());
  }
  long got = 0;
  int silences = 0;
  while (got < o.samples) {
    (void)client->wait(nc.silence_timeout_us);
    ftskill::RawGaugeSample s;
    const ftskill::Status st = client->read(s);
    if (st == ftskill::Status::kOk) {
      silences = 0;
      ++got;
      csv.row(p.process(s));
    } else if (st == ftskill::Status::kTimeout) {
      csv.row(p.report_fault(ft::FtFault::kDataReadyTimeout, clock.now_us()));
      if (++silences >= 3) {
        throw CommandError(ftskill::host::kExitIoError, "--netft: " + o.netft_host + ":" + std::to_string(o.netft_port) +
                                                            " silent for 3 x " + std::to_string(o.netft_timeout_ms) +
                                                            " ms after " + std::to_string(got) + " samples");
      }
    }
  }
  client->stop_streaming();
}

int run(const FtOptions& o) {
  if (o.input.empty() == o.netft_host.empty()) {
    throw CommandError(ftskill::host::kExitUsage, "give exactly one of --input FILE or --netft HOST");
  }
  ftskill::ft_replay::Trace trace;
  try {
    if (!o.input.empty()) trace = ftskill::ft_replay::read_trace_file(o.input);
  } catch (const ftskill::ft_replay::TraceError& e) {
    throw CommandError(ftskill::host::kExitBadInput, e.what());
  }
  ft::FtConfig cfg;
  cfg.calibration.channels = 0;  // "none given": a counts trace needs one from --config
  if (!o.netft_host.empty()) {
    // Net F/T counts are 32-bit per-axis values: no 24-bit rails, status errors are faults.
    cfg.calibration = ft::diagonal_calibration(static_cast<float>(o.counts_per_force), static_cast<float>(o.counts_per_torque));
    cfg.health.count_min = INT32_MIN;
    cfg.health.count_max = INT32_MAX;
    cfg.overload.rail_low = INT32_MIN;
    cfg.overload.rail_high = INT32_MAX;
    cfg.health.device_status_fault_mask = ftskill::netft::kStatusError;
  }
  std::string source = "defaults";
  try {
    if (!o.config.empty()) {
      cfg = ftskill::host::read_ft_config_file(o.config, cfg);
      source = o.config;
    }
  } catch (const ftskill::host::ConfigError& e) {
    throw CommandError(ftskill::host::kExitBadInput, e.what());
  }
  if (cfg.calibration.channels == 0) {
    if (trace.kind == ftskill::ft_replay::TraceKind::kCounts) {
      throw CommandError(ftskill::host::kExitBadInput, o.input + ": a trace of gauge counts needs a [calibration] in --config");
    }
    cfg.calibration = ft::diagonal_calibration(1.0f, 1.0f);  // unused: wrenches skip calibration
  }
  if (o.rate_hz > 0.0) cfg.filter.sample_rate_hz = static_cast<float>(o.rate_hz);
  auto pipeline = std::make_unique<ft::FtPipeline>();
  configure_or_throw(*pipeline, cfg, source);

  std::ofstream file;
  if (!o.output.empty()) {
    file.open(o.output);
    if (!file) throw CommandError(ftskill::host::kExitIoError, "--output: cannot write " + o.output);
  }
  std::ostream& out = o.output.empty() ? std::cout : file;
  CsvWriter csv(out);
  if (!o.input.empty()) run_trace(o, trace, *pipeline, csv);
  else run_netft(o, *pipeline, csv);
  out.flush();
  if (!out) throw CommandError(ftskill::host::kExitIoError, "writing the output failed");
  write_summary(o, *pipeline);
  return ftskill::host::kExitOk;
}

}  // namespace

void register_ft(CLI::App& app) {
  auto o = std::make_shared<FtOptions>();
  CLI::App* cmd = app.add_subcommand("ft", "Run the F/T pipeline over a recorded trace or a Net F/T");
  cmd->add_option("--input", o->input, "CSV trace of gauge counts or wrenches (drivers/ft_replay format)");
  cmd->add_option("--netft", o->netft_host, "read a live ATI Net F/T at HOST (RDT over UDP)");
  cmd->add_option("--netft-port", o->netft_port, "Net F/T RDT port")->check(CLI::Range(1, 65535))->capture_default_str();
  cmd->add_option("--samples", o->samples, "Net F/T samples to read")->check(CLI::Range(1L, 100000000L))->capture_default_str();
  cmd->add_option("--counts-per-force", o->counts_per_force, "Net F/T counts per N")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--counts-per-torque", o->counts_per_torque, "Net F/T counts per N·m")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--netft-timeout-ms", o->netft_timeout_ms, "Net F/T silence before a timeout fault")
      ->check(CLI::Range(1, 60000))->capture_default_str();
  cmd->add_option("--config", o->config, "pipeline configuration (TOML, docs/ft-pipeline.md)");
  cmd->add_option("--rate", o->rate_hz, "sample rate in Hz (overrides the configuration's sample_rate_hz)")
      ->check(CLI::Range(1.0, 100000.0));
  cmd->add_option("--timeout-ms", o->timeout_ms, "trace gap reported as data_ready_timeout")
      ->check(CLI::Range(0.001, 1e6))->capture_default_str();
  cmd->add_option("--output", o->output, "write the processed CSV to FILE instead of stdout");
  cmd->add_option("--json", o->json, "write the counters as JSON to FILE");
  cmd->add_flag("--quiet", o->quiet, "no summary on stderr");
  cmd->callback([o]() { ftskill::host::run_command("ft", [&] { return run(*o); }); });
}
