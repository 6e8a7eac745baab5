// `ftskill capture`: decodes, checks and reconstructs assembly sessions from CAN bus captures
// (candump logs, pcap, pcapng; docs/capture-analysis.md). A contract: keep names and fields stable.
//
//   ftskill capture FILE... [--dbc FILE] [--bus-dbc FILE]... [--node N] [--json FILE] [--csv DIR]
//                   [--plots DIR] [--heartbeat-timeout MS] [--board-heartbeat-timeout MS]
//                   [--torque-scale S] [--socketcan-id-order auto|network|host]
//                   [--candump-relative-times auto|delta|zero] [--quiet] [--progress|--no-progress]
// FILE "-" is stdin. Several files are merged in time order. `--bus-dbc` (repeatable) adds the
// cell's DBC files for the other nodes' frames; an id defined twice goes to the first file given
// (`--dbc` first) and the clash is reported. Exit status:
//   0  nothing wrong;  1  the bus carried errors (E2E, wrong lengths, error frames, heartbeat gaps)
//   or an insertion failed;  3  a capture file is malformed (bad lines, truncated, time going
//   backwards) or a DBC file has defects (each warned, the rest read);  4  a file cannot be opened
//   or an output cannot be written.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "capture/bus_traffic.hpp"
#include "capture/dbc.hpp"
#include "capture/merged_capture.hpp"
#include "capture/report.hpp"
#include "capture/session_analysis.hpp"
#include "host/exit_code.hpp"

#ifndef FTSKILL_DEFAULT_DBC
#define FTSKILL_DEFAULT_DBC "docs/ftskill.dbc"
#endif

namespace {

using namespace ftskill;
using namespace ftskill::capture;

struct CaptureOptions {
  std::vector<std::string> files;
  std::string dbc = FTSKILL_DEFAULT_DBC;
  std::vector<std::string> bus_dbc;
  std::string id_order = "auto", relative_times = "auto";
  std::string json_path, csv_dir, plots_dir;
  int node_id = 1;
  double heartbeat_timeout_ms = 100.0;
  double board_heartbeat_timeout_ms = 0.0;
  double torque_scale = 100.0;
  bool quiet = false;
  bool progress = false, no_progress = false;
};

class Progress {
 public:
  Progress(bool enabled, std::uint64_t total_bytes)
      : enabled_(enabled), total_(total_bytes), tty_(isatty(2) != 0), start_(std::chrono::steady_clock::now()), last_(start_) {}
  void update(std::uint64_t frames, std::uint64_t bytes) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    print(frames, bytes, false);
  }
  void done(std::uint64_t frames, std::uint64_t bytes) {
    if (enabled_) print(frames, bytes, true);
  }

 private:
  void print(std::uint64_t frames, std::uint64_t bytes, bool final) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char pct[16] = "";
    if (total_ > 0) std::snprintf(pct, sizeof pct, " (%.0f%%)", 100.0 * static_cast<double>(bytes) / static_cast<double>(total_));
    std::fprintf(stderr, "%scapture: %.1f MB%s, %.2f M frames, %.1f s, %.2f M frames/s%s", tty_ ? "\r" : "",
                 static_cast<double>(bytes) / 1e6, pct, static_cast<double>(frames) / 1e6, s,
                 s > 0 ? static_cast<double>(frames) / 1e6 / s : 0.0, (tty_ && !final) ? "" : "\n");
    std::fflush(stderr);
  }
  bool enabled_;
  std::uint64_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

// Reads one DBC file; its warnings go to stderr, counted in `defects`.
Dbc read_dbc(const std::string& path, const char* option, std::uint64_t& defects) {
  Dbc db;
  try {
    db = parse_dbc_file(path);
  } catch (const DbcError& e) {
    throw host::CommandError(host::kExitBadInput, std::string(option) + ": " + e.what());
  }
  for (const auto& w : db.warnings) std::fprintf(stderr, "ftskill capture: %s: %s\n", option, w.c_str());
  defects += db.warnings.size();
  return db;
}

ReadOptions read_options(const CaptureOptions& o) {
  ReadOptions r;
  r.id_order = o.id_order == "network" ? SocketCanIdOrder::kNetwork
               : o.id_order == "host"  ? SocketCanIdOrder::kHost
                                       : SocketCanIdOrder::kAuto;
  r.relative_times = o.relative_times == "delta"  ? RelativeTimes::kDelta
                     : o.relative_times == "zero" ? RelativeTimes::kZero
                                                  : RelativeTimes::kAuto;
  return r;
}

int run(const CaptureOptions& o) {
  std::uint64_t dbc_defects = 0;
  const Dbc dbc = read_dbc(o.dbc, "--dbc", dbc_defects);
  std::vector<Dbc> bus_dbcs;
  for (const auto& path : o.bus_dbc) bus_dbcs.push_back(read_dbc(path, "--bus-dbc", dbc_defects));
  BusTraffic bus(dbc, o.node_id);
  for (const auto& b : bus_dbcs) bus.add_dbc(b);
  for (const auto& c : bus.clashes()) {
    std::fprintf(stderr, "ftskill capture: --bus-dbc: %s defines id 0x%X (%s), already %s of %s, which wins\n",
                 c.dropped_file.c_str(), c.id, c.dropped_message.c_str(), c.kept_message.c_str(), c.kept_file.c_str());
  }
  const ReadOptions ro = read_options(o);
  IssueLog issues;
  MergedCapture capture;
  std::vector<FileSummary> files;
  std::uint64_t total_bytes = 0;
  bool unreadable = false;
  for (const auto& path : o.files) {
    try {
      capture.add(open_capture(path, static_cast<std::uint16_t>(files.size()), issues, ro), path);
    } catch (const CaptureOpenError& e) {
      issues.add(IssueKind::kUnreadable, path, 0, false, e.what());
      std::fprintf(stderr, "ftskill capture: %s\n", e.what());
      unreadable = true;
      continue;
    }
    struct stat st {};
    if (path != "-" && ::stat(path.c_str(), &st) == 0) total_bytes += static_cast<std::uint64_t>(st.st_size);
    files.push_back({path == "-" ? "<stdin>" : path, "", 0, 0, {}});
  }

  AnalysisOptions ao;
  ao.node_id = o.node_id;
  ao.robot_heartbeat_timeout_s = o.heartbeat_timeout_ms * 1e-3;
  ao.board_heartbeat_timeout_s = o.board_heartbeat_timeout_ms * 1e-3;
  ao.torque_scale = o.torque_scale;
  ao.decode_every_signal = !o.csv_dir.empty();
  ObserverChain chain;
  std::unique_ptr<CsvWriter> csv, bus_csv;
  std::unique_ptr<PlotWriter> plots;
  try {
    if (!o.csv_dir.empty()) chain.add((csv = std::make_unique<CsvWriter>(o.csv_dir, dbc)).get());
    if (!o.csv_dir.empty() && !bus_dbcs.empty()) {
      bus_csv = std::make_unique<CsvWriter>(o.csv_dir, bus.messages(), bus_csv_names(bus, dbc));
      bus.set_observer(bus_csv.get());
    }
    if (!o.plots_dir.empty()) chain.add((plots = std::make_unique<PlotWriter>(o.plots_dir)).get());
  } catch (const std::runtime_error& e) {
    throw host::CommandError(host::kExitIoError, e.what());
  }
  SessionAnalysis analysis(dbc, ao, (csv || plots) ? &chain : nullptr, bus_dbcs.empty() ? nullptr : &bus);

  const bool show = !o.no_progress && (o.progress || total_bytes >= (64u << 20));
  Progress progress(show, total_bytes);
  CaptureFrame f;
  std::uint64_t n = 0;
  std::vector<std::uint64_t> per_file(files.size(), 0);
  while (capture.next(f)) {
    analysis.add(f);
    if (f.source < per_file.size()) ++per_file[f.source];
    if ((++n & 0xFFFFu) == 0) progress.update(n, capture.bytes_read());
  }
  analysis.finish();
  progress.done(n, capture.bytes_read());
  for (std::size_t i = 0; i < files.size() && i < capture.size(); ++i) {
    files[i].format = capture.source(i).format();
    files[i].frames = per_file[i];
    files[i].bytes = capture.source(i).bytes_read();
    files[i].notes = capture.source(i).notes();
  }

  const AnalysisResult& r = analysis.result();
  std::vector<std::string> pngs;
  try {
    if (csv) csv->finish(r);
    if (bus_csv) bus_csv->flush();
    if (plots) pngs = plots->finish(r, dbc);
  } catch (const std::runtime_error& e) {
    throw host::CommandError(host::kExitIoError, e.what());
  }
  const double duration_s = static_cast<double>(r.last_ns - r.first_ns) * 1e-9;
  if (!o.quiet) {
    write_table(stdout, r, dbc, issues, files);
    if (!bus_dbcs.empty()) write_bus_table(stdout, bus, duration_s);
    for (const auto& p : pngs) std::printf("plot: %s\n", p.c_str());
  }
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    if (!out) throw host::CommandError(host::kExitIoError, "--json: cannot write " + o.json_path);
    nlohmann::json doc = to_json(r, dbc, issues, files, o.node_id);
    doc["dbc"] = dbc_json(dbc, bus_dbcs);
    if (!bus_dbcs.empty()) doc["bus"] = bus_json(bus, duration_s);
    out << doc.dump(2) << "\n";
    if (!out) throw host::CommandError(host::kExitIoError, "--json: cannot write " + o.json_path);
  }
  if (unreadable) return host::kExitIoError;
  if (dbc_defects > 0) {
    std::fprintf(stderr, "ftskill capture: %llu defect(s) in the DBC files (each warned above; the rest was read)\n",
                 static_cast<unsigned long long>(dbc_defects));
    return host::kExitBadInput;
  }
  if (issues.total() > 0) {
    std::fprintf(stderr, "ftskill capture: %llu problem(s) in the capture files (first: %s: %s)\n",
                 static_cast<unsigned long long>(issues.total()), issues.kept().front().file.c_str(),
                 issues.kept().front().message.c_str());
    return host::kExitBadInput;
  }
  bool failed = false;
  for (const auto& in : r.insertions) failed = failed || in.failed();
  if (r.error_count() > 0 || failed) return host::kExitFailure;
  return host::kExitOk;
}

}  // namespace

void register_capture(CLI::App& app) {
  auto opts = std::make_shared<CaptureOptions>();
  CLI::App* cmd = app.add_subcommand("capture", "Decode, check and reconstruct assembly sessions from CAN captures");
  cmd->add_option("files", opts->files, "candump logs, pcap or pcapng files ('-' = stdin), merged in time order")->required();
  cmd->add_option("--dbc", opts->dbc, "the protocol's DBC")->capture_default_str();
  cmd->add_option("--bus-dbc", opts->bus_dbc,
                  "a DBC of the cell's other nodes (repeatable; an id defined twice goes to the first file given)");
  cmd->add_option("--socketcan-id-order", opts->id_order,
                  "byte order of the SocketCAN id word in pcap/pcapng: auto (detected per file), network, host")
      ->check(CLI::IsMember({"auto", "network", "host"}))->capture_default_str();
  cmd->add_option("--candump-relative-times", opts->relative_times,
                  "candump screen timestamps of fewer than 10 digits: auto, delta (-td), zero (-tz)")
      ->check(CLI::IsMember({"auto", "delta", "zero"}))->capture_default_str();
  cmd->add_option("--node", opts->node_id, "board node id (ids = DBC id - 1 + node)")->check(CLI::Range(1, 15))->capture_default_str();
  cmd->add_option("--json", opts->json_path, "write the report as JSON to FILE");
  cmd->add_option("--csv", opts->csv_dir, "write one CSV per signal group into DIR");
  cmd->add_option("--plots", opts->plots_dir, "render PNG plots into DIR (gnuplot)");
  cmd->add_option("--heartbeat-timeout", opts->heartbeat_timeout_ms, "robot heartbeat timeout, ms")
      ->check(CLI::Range(1.0, 60000.0))->capture_default_str();
  cmd->add_option("--board-heartbeat-timeout", opts->board_heartbeat_timeout_ms,
                  "board heartbeat timeout, ms (0: twice its GenMsgCycleTime)")->check(CLI::Range(0.0, 60000.0))->capture_default_str();
  cmd->add_option("--torque-scale", opts->torque_scale, "S of the merit figure, N·m units (seed 000 Eq. 2)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  cmd->add_flag("--quiet", opts->quiet, "no table on stdout");
  auto* p = cmd->add_flag("--progress", opts->progress, "always show the progress line on stderr");
  cmd->add_flag("--no-progress", opts->no_progress, "never show the progress line")->excludes(p);
  cmd->callback([opts]() { ftskill::host::run_command("capture", [&] { return run(*opts); }); });
}
