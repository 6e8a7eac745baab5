// ports/linux/capture/report.hpp — what `ftskill capture` writes: the table on stdout, the JSON
// document, CSV files (one per DBC message, i.e. per signal group, plus the derived wrench totals
// and the insertions) and the plots (gnuplot, PNG). Host-only.
//
// JSON (the contract of `ftskill capture --json`; fields are added, never renamed):
//   files[]      {path, format, frames, bytes}
//   frames       {total, data, remote, error, fd, unknown, first_time, last_time, duration_s}
//   by_name      {MESSAGE: {id, frames, rate_hz, wrong_length, remote, e2e?: {checked, crc_failures,
//                 counter_gaps, frames_lost, repeats, invalid_counter}}}, keyed by DBC message name
//   unknown_ids  {"0x123": frames}
//   errors       {total, e2e{...}, wrong_length, remote, bus{class: frames}, heartbeat_gaps,
//                 capture{total, malformed, truncated, ..., issues[]}, events_total, events[]}
//   faults[]     {time, code, name, emcy, data}
//   insertions[] one per insertion (kind "insert"); acquisitions[] the same for "acquire"
//   notes[]      what the analysis could not do (a DBC without a message it needs)
//   dbc          {files[]: {path, role "protocol"|"bus", encoding, messages, warnings[]}}
//   bus          (with --bus-dbc) {frames, clashes[]: {id, kept: {file, message}, dropped: {file,
//                 message}}, messages: {MESSAGE: {id, file, frames, rate_hz, wrong_length, remote,
//                 signals: {SIGNAL: {unit, count, min, max, mean, last, last_text?}}}}}, keyed by
//                 message name (NAME@ID when two files use one name)
//   files[].notes  what each reader decided (screen format, id byte order, skipped packets)
// Times are seconds since the Unix epoch as the capture gives them (6 decimals).
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture/bus_traffic.hpp"
#include "capture/capture_frame.hpp"
#include "capture/session_analysis.hpp"

namespace ftskill::capture {

struct FileSummary {
  std::string path, format;
  std::uint64_t frames = 0, bytes = 0;
  std::vector<std::string> notes;
};

nlohmann::json to_json(const AnalysisResult& r, const Dbc& dbc, const IssueLog& issues,
                       const std::vector<FileSummary>& files, int node_id);
void write_table(std::FILE* out, const AnalysisResult& r, const Dbc& dbc, const IssueLog& issues,
                 const std::vector<FileSummary>& files);
// The DBC files read (the protocol's first) with their encodings and warnings.
nlohmann::json dbc_json(const Dbc& protocol, const std::vector<Dbc>& bus);
// The `bus` object above; `duration_s` is the capture's (rates are over the whole capture).
nlohmann::json bus_json(const BusTraffic& bus, double duration_s);
// The table's bus part: one line per bus message seen, the clashes.
void write_bus_table(std::FILE* out, const BusTraffic& bus, double duration_s);
// The CSV file name of each bus message: NAME.csv, or NAME_0xID.csv when the name is the
// protocol's, a derived file's (wrench_totals, insertions) or an earlier bus message's.
std::vector<std::string> bus_csv_names(const BusTraffic& bus, const Dbc& protocol);

// Fans the analysis' observations out to several observers.
class ObserverChain final : public AnalysisObserver {
 public:
  void add(AnalysisObserver* o) { list_.push_back(o); }
  void on_message(int m, const CaptureFrame& f, const double* v) override {
    for (auto* o : list_) o->on_message(m, f, v);
  }
  void on_wrench(std::int64_t t, const double* f3, const double* m3, double tf, double tm, double merit) override {
    for (auto* o : list_) o->on_wrench(t, f3, m3, tf, tm, merit);
  }
  void on_zone(std::int64_t t, int z) override {
    for (auto* o : list_) o->on_zone(t, z);
  }
  void on_motion(int n, std::int64_t t, int p, int ph, double x, double y) override {
    for (auto* o : list_) o->on_motion(n, t, p, ph, x, y);
  }

 private:
  std::vector<AnalysisObserver*> list_;
};

// --csv DIR: NAME.csv per DBC message seen (time_s, file, record, every signal), wrench_totals.csv, and
// insertions.csv after finish(). Throws std::runtime_error naming the file it cannot write.
// `file_names` (one per message) replaces NAME.csv: the bus messages' writer (bus_csv_names),
// which is only flushed, never finished.
class CsvWriter final : public AnalysisObserver {
 public:
  CsvWriter(const std::string& dir, const Dbc& dbc, std::vector<std::string> file_names = {});
  ~CsvWriter() override;
  void on_message(int m, const CaptureFrame& f, const double* v) override;
  void on_wrench(std::int64_t t, const double* f3, const double* m3, double tf, double tm, double merit) override;
  void finish(const AnalysisResult& r);
  void flush();

 private:
  std::FILE* open(const std::string& name);
  std::string dir_;
  const Dbc& dbc_;
  std::vector<std::string> names_;
  std::vector<std::FILE*> files_;
  std::FILE* wrench_ = nullptr;
  std::vector<std::FILE*> all_;
};

// --plots DIR: streams the series to DIR/*.dat while the capture is read, then renders
// force_torque.png (zones shaded), merit.png, motions.png and xy_path.png with gnuplot
// (DIR/plots.gp is kept so the plots can be restyled and re-run).
class PlotWriter final : public AnalysisObserver {
 public:
  explicit PlotWriter(const std::string& dir);
  ~PlotWriter() override;
  void on_wrench(std::int64_t t, const double* f3, const double* m3, double tf, double tm, double merit) override;
  void on_zone(std::int64_t t, int z) override;
  void on_motion(int n, std::int64_t t, int p, int ph, double x, double y) override;
  // Writes the remaining data and runs gnuplot; returns the PNG paths written.
  std::vector<std::string> finish(const AnalysisResult& r, const Dbc& dbc);

 private:
  std::string dir_;
  std::FILE* wrench_ = nullptr;
  std::FILE* zones_ = nullptr;
  std::FILE* path_ = nullptr;
  bool have_origin_ = false;
  std::int64_t origin_ns_ = 0;
  int zone_ = -1;
  std::int64_t zone_start_ = 0;
  int path_insertion_ = 0;
  std::uint64_t motions_[12][4] = {};
  std::int64_t last_t_ = 0;
  std::uint64_t wrench_rows_ = 0, zone_rows_[4] = {};
  int path_blocks_ = 0;
  double last_wrench_s_ = 0.0;
  double t(std::int64_t ns);
};

}  // namespace ftskill::capture
