// ports/linux/capture/report.cpp — table, JSON, CSV and plots of a capture analysis.
#include "capture/report.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "core/motion.hpp"

namespace ftskill::capture {
namespace {

constexpr const char* kPhaseNames[4] = {"alignment", "insertion", "exploration", "recovery"};

double secs(std::int64_t ns) { return std::round(static_cast<double>(ns) * 1e-3) * 1e-6; }
std::string hex_id(std::uint32_t id, bool ext) {
  char b[16];
  std::snprintf(b, sizeof b, ext ? "0x%08X" : "0x%03X", id);
  return b;
}
const char* primitive_name(int p) { return to_string(static_cast<MotionPrimitive>(p)); }

std::string zone_name(const Dbc& dbc, int z) {
  const DbcMessage* m = dbc.find("FT_STATUS");
  if (m != nullptr) {
    const int i = m->signal_index("Zone");
    if (i >= 0) {
      const char* n = m->signals[static_cast<std::size_t>(i)].value_name(z);
      if (n != nullptr) return n;
    }
  }
  return std::to_string(z);
}

nlohmann::json latency_json(const LatencyStats& l) {
  return {{"count", l.stats.count},          {"mean", l.stats.mean() * 1e3},  {"min", l.stats.min * 1e3},
          {"p50", l.percentile(50) * 1e3},   {"p95", l.percentile(95) * 1e3}, {"p99", l.percentile(99) * 1e3},
          {"max", l.stats.max * 1e3}};
}
nlohmann::json stats_json(const RunningStats& s, double scale = 1.0) {
  return {{"count", s.count}, {"mean", s.mean() * scale}, {"min", s.min * scale}, {"max", s.max * scale}};
}

nlohmann::json insertion_json(const Insertion& in, const Dbc& dbc) {
  nlohmann::json j;
  j["number"] = in.number;
  j["kind"] = in.kind;
  j["start_time"] = secs(in.start_ns);
  j["end_time"] = secs(in.end_ns);
  j["duration_s"] = static_cast<double>(in.end_ns - in.start_ns) * 1e-9;
  j["started_by"] = in.start_reason;
  j["outcome"] = in.outcome;
  j["failed"] = in.failed();
  j["stop_reason"] = in.stop_reason;
  j["option"] = in.option;
  j["target_depth_mm"] = in.target_depth_um * 1e-3;
  nlohmann::json prim = nlohmann::json::object();
  for (int p = 0; p < 12; ++p) prim[primitive_name(p)] = in.motions_by_primitive[static_cast<std::size_t>(p)];
  nlohmann::json phase = nlohmann::json::object();
  for (int p = 0; p < 4; ++p) phase[kPhaseNames[p]] = in.motions_by_phase[static_cast<std::size_t>(p)];
  j["motions"] = {{"total", in.motions},         {"alignment", in.motions_by_phase[0]},
                  {"insertion", in.motions_by_phase[1]}, {"by_primitive", prim},
                  {"by_phase", phase},           {"retries", in.retries},
                  {"acks_done", in.acks_done},   {"acks_failed", in.acks_failed},
                  {"unacknowledged", in.unacknowledged}};
  j["alignment_motions"] = in.alignment_motions();
  j["patterns_learned"] = in.patterns_learned();
  j["counts_from"] = in.have_progress ? "FT_PROGRESS" : "frames";
  if (in.have_progress) {
    j["board_counts"] = {{"motions", in.board_motions},
                         {"alignment_motions", in.board_alignment},
                         {"patterns_learned", in.board_learned},
                         {"z_minus_motions", in.board_z_minus}};
  }
  j["knowledge_base"] = {{"ekb_first", in.ekb_first}, {"ekb_last", in.ekb_last}, {"pkb_first", in.pkb_first},
                         {"pkb_last", in.pkb_last}, {"seen", in.have_kb}};
  nlohmann::json zones = nlohmann::json::object(), ztime = nlohmann::json::object(), zseq = nlohmann::json::array();
  for (int z = 1; z < 4; ++z) {
    zones[zone_name(dbc, z)] = in.zone_entries[static_cast<std::size_t>(z)];
    ztime[zone_name(dbc, z)] = in.zone_time_s[static_cast<std::size_t>(z)];
  }
  for (int z : in.zone_sequence) zseq.push_back(zone_name(dbc, z));
  j["zones_entered"] = zones;
  j["zone_time_s"] = ztime;
  j["zone_sequence"] = zseq;
  j["progress_max_percent"] = in.progress_max;
  if (in.monitor_reports > 0) {
    nlohmann::json trace = nlohmann::json::array();
    for (const auto& u : in.monitor_trace) trace.push_back({u[0], u[1], u[2]});
    j["monitor"] = {{"reports", in.monitor_reports},   {"in_contact", in.monitor_in_contact},
                    {"unknown", in.monitor_unknown},   {"unknown_states", in.monitor_unknown_states},
                    {"trace", trace}};
  }
  j["fault_bits"] = in.fault_bits;
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& f : in.faults) {
    faults.push_back({{"time", secs(f.time_ns)}, {"code", f.code}, {"name", f.name}, {"emcy", f.emcy}, {"data", f.data}});
  }
  j["faults"] = faults;
  j["force_n"] = {{"peak", in.force.max}, {"mean", in.force.mean()}, {"samples", in.force.count}};
  j["torque_nm"] = {{"peak", in.torque.max}, {"mean", in.torque.mean()}, {"samples", in.torque.count}};
  j["merit"] = {{"peak", in.merit.max}, {"mean", in.merit.mean()}, {"samples", in.merit.count}};
  j["latency_ms"] = {{"wrench_to_correction", latency_json(in.wrench_to_correction)},
                     {"every_wrench_to_next_correction", stats_json(in.every_wrench_to_correction, 1e3)},
                     {"correction_to_ack", latency_json(in.correction_to_ack)}};
  j["path"] = {{"x_mm", in.x_um * 1e-3}, {"y_mm", in.y_um * 1e-3}, {"z_mm", in.z_um * 1e-3}, {"rz_deg", in.rz_mdeg * 1e-3}};
  return j;
}

}  // namespace

nlohmann::json to_json(const AnalysisResult& r, const Dbc& dbc, const IssueLog& issues,
                       const std::vector<FileSummary>& files, int node_id) {
  nlohmann::json j;
  j["files"] = nlohmann::json::array();
  for (const auto& f : files) {
    nlohmann::json e = {{"path", f.path}, {"format", f.format}, {"frames", f.frames}, {"bytes", f.bytes}};
    if (!f.notes.empty()) e["notes"] = f.notes;
    j["files"].push_back(e);
  }
  const double duration = static_cast<double>(r.last_ns - r.first_ns) * 1e-9;
  j["frames"] = {{"total", r.frames},         {"data", r.data_frames},
                 {"remote", r.remote_frames}, {"error", r.error_frames},
                 {"fd", r.fd_frames},         {"unknown", r.unknown_frames},
                 {"first_time", secs(r.first_ns)}, {"last_time", secs(r.last_ns)},
                 {"duration_s", duration}};
  j["node_id"] = node_id;
  nlohmann::json by = nlohmann::json::object();
  E2eTally total;
  std::uint64_t wrong_length = 0, remote = 0;
  for (std::size_t i = 0; i < dbc.messages.size(); ++i) {
    const DbcMessage& m = dbc.messages[i];
    const MessageTally& t = r.by_message[i];
    nlohmann::json e;
    e["id"] = hex_id(m.id + static_cast<std::uint32_t>(node_id - 1), m.extended);
    e["frames"] = t.frames;
    e["rate_hz"] = duration > 0 ? static_cast<double>(t.frames) / duration : 0.0;
    e["wrong_length"] = t.wrong_length;
    e["remote"] = t.remote;
    wrong_length += t.wrong_length;
    remote += t.remote;
    const E2eTally& x = r.e2e[i];
    if (m.signal_index("Crc") >= 0 && m.signal_index("Counter") >= 0) {
      e["e2e"] = {{"checked", x.checked},           {"crc_failures", x.crc_failures}, {"counter_gaps", x.counter_gaps},
                  {"frames_lost", x.frames_lost},   {"repeats", x.repeats},           {"invalid_counter", x.invalid_counter}};
    }
    total.checked += x.checked;
    total.crc_failures += x.crc_failures;
    total.counter_gaps += x.counter_gaps;
    total.frames_lost += x.frames_lost;
    total.repeats += x.repeats;
    total.invalid_counter += x.invalid_counter;
    by[m.name] = e;
  }
  j["by_name"] = by;
  nlohmann::json unk = nlohmann::json::object();
  for (const auto& [key, n] : r.unknown_ids) unk[hex_id(key & 0x1FFFFFFFu, (key & 0x80000000u) != 0)] = n;
  j["unknown_ids"] = unk;
  nlohmann::json err;
  err["total"] = r.error_count() + issues.total();
  err["e2e"] = {{"checked", total.checked},         {"crc_failures", total.crc_failures}, {"counter_gaps", total.counter_gaps},
                {"frames_lost", total.frames_lost}, {"repeats", total.repeats},           {"invalid_counter", total.invalid_counter}};
  err["wrong_length"] = wrong_length;
  err["remote"] = remote;
  nlohmann::json bus = nlohmann::json::object();
  for (const auto& [k, n] : r.bus_errors) bus[k] = n;
  err["bus"] = bus;
  err["error_frames"] = r.error_frames;
  err["heartbeat_gaps"] = r.heartbeat_gaps;
  nlohmann::json cap;
  cap["total"] = issues.total();
  for (int k = 0; k < 6; ++k) cap[to_string(static_cast<IssueKind>(k))] = issues.count(static_cast<IssueKind>(k));
  cap["issues"] = nlohmann::json::array();
  for (const auto& i : issues.kept()) {
    cap["issues"].push_back({{"kind", to_string(i.kind)}, {"file", i.file}, {i.where_is_line ? "line" : "offset", i.where},
                             {"message", i.message}});
  }
  err["capture"] = cap;
  err["events_total"] = r.events_total;
  err["events"] = nlohmann::json::array();
  for (const auto& e : r.events) {
    err["events"].push_back({{"time", secs(e.time_ns)}, {"kind", e.kind}, {"message", e.message},
                             {"file", e.source < files.size() ? files[e.source].path : ""}, {"record", e.record}});
  }
  j["errors"] = err;
  j["faults"] = nlohmann::json::array();
  for (const auto& f : r.faults) {
    j["faults"].push_back({{"time", secs(f.time_ns)}, {"code", f.code}, {"name", f.name}, {"emcy", f.emcy}, {"data", f.data}});
  }
  j["faults_total"] = r.faults_total;
  j["insertions"] = nlohmann::json::array();
  j["acquisitions"] = nlohmann::json::array();
  for (const auto& in : r.insertions) (in.kind == "insert" ? j["insertions"] : j["acquisitions"]).push_back(insertion_json(in, dbc));
  j["notes"] = r.notes;
  j["board"] = {{"protocol_version", r.board.protocol_version}, {"strategy", r.board.strategy},
                {"monitors", r.board.monitors}, {"configuration", r.board.configuration},
                {"strategy_changes", r.board.strategy_changes}};
  return j;
}

void write_table(std::FILE* out, const AnalysisResult& r, const Dbc& dbc, const IssueLog& issues,
                 const std::vector<FileSummary>& files) {
  const double duration = static_cast<double>(r.last_ns - r.first_ns) * 1e-9;
  std::fprintf(out, "capture: %zu file(s), %llu frames (%llu data, %llu remote, %llu error, %llu FD) over %.3f s\n",
               files.size(), static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.data_frames),
               static_cast<unsigned long long>(r.remote_frames), static_cast<unsigned long long>(r.error_frames),
               static_cast<unsigned long long>(r.fd_frames), duration);
  for (const auto& f : files) {
    std::fprintf(out, "  %-40s %-8s %10llu frames %12llu bytes\n", f.path.c_str(), f.format.c_str(),
                 static_cast<unsigned long long>(f.frames), static_cast<unsigned long long>(f.bytes));
    for (const auto& n : f.notes) std::fprintf(out, "    %s\n", n.c_str());
  }
  std::fprintf(out, "\n%-24s %-6s %10s %9s %7s %7s %9s %8s\n", "message", "id", "frames", "rate/s", "badlen", "crc",
               "gaps/lost", "repeats");
  for (std::size_t i = 0; i < dbc.messages.size(); ++i) {
    const auto& m = dbc.messages[i];
    const auto& t = r.by_message[i];
    const auto& e = r.e2e[i];
    char gaps[32] = "-", crc[16] = "-", rep[16] = "-";
    if (e.checked > 0) {
      std::snprintf(gaps, sizeof gaps, "%llu/%llu", static_cast<unsigned long long>(e.counter_gaps),
                    static_cast<unsigned long long>(e.frames_lost));
      std::snprintf(crc, sizeof crc, "%llu", static_cast<unsigned long long>(e.crc_failures));
      std::snprintf(rep, sizeof rep, "%llu", static_cast<unsigned long long>(e.repeats));
    }
    std::fprintf(out, "%-24s %-6s %10llu %9.1f %7llu %7s %9s %8s\n", m.name.c_str(), hex_id(m.id, m.extended).c_str(),
                 static_cast<unsigned long long>(t.frames), duration > 0 ? static_cast<double>(t.frames) / duration : 0.0,
                 static_cast<unsigned long long>(t.wrong_length + t.remote), crc, gaps, rep);
  }
  std::fprintf(out, "%-24s %-6s %10llu", "(unknown ids)", "", static_cast<unsigned long long>(r.unknown_frames));
  int shown = 0;
  for (const auto& [key, n] : r.unknown_ids) {
    if (shown++ == 8) {
      std::fprintf(out, " ...");
      break;
    }
    std::fprintf(out, " %s:%llu", hex_id(key & 0x1FFFFFFFu, (key & 0x80000000u) != 0).c_str(), static_cast<unsigned long long>(n));
  }
  std::fprintf(out, "\n\nerrors: %llu on the bus, %llu in the capture files; heartbeat gaps %llu, error frames %llu\n",
               static_cast<unsigned long long>(r.error_count()), static_cast<unsigned long long>(issues.total()),
               static_cast<unsigned long long>(r.heartbeat_gaps), static_cast<unsigned long long>(r.error_frames));
  for (const auto& [k, n] : r.bus_errors) std::fprintf(out, "  bus %-30s %llu\n", k.c_str(), static_cast<unsigned long long>(n));
  int listed = 0;
  for (const auto& i : issues.kept()) {
    if (listed++ == 10) break;
    std::fprintf(out, "  %s:%s%llu: %s: %s\n", i.file.c_str(), i.where_is_line ? "" : "@", static_cast<unsigned long long>(i.where),
                 to_string(i.kind), i.message.c_str());
  }
  listed = 0;
  for (const auto& e : r.events) {
    if (listed++ == 10) break;
    std::fprintf(out, "  %+.6f s %-20s %s\n", static_cast<double>(e.time_ns - r.first_ns) * 1e-9, e.kind.c_str(), e.message.c_str());
  }
  if (r.events_total > 10) std::fprintf(out, "  ... %llu events in all (see --json)\n", static_cast<unsigned long long>(r.events_total));
  for (const auto& n : r.notes) std::fprintf(out, "  note: %s\n", n.c_str());
  if (r.board.protocol_version >= 2) {
    std::fprintf(out, "\nboard: protocol version %d, strategy %s, monitors 0x%02X, configuration %s\n",
                 r.board.protocol_version, r.board.strategy.c_str(), static_cast<unsigned>(r.board.monitors),
                 r.board.configuration.c_str());
  } else if (r.board.protocol_version == 1) {
    std::fprintf(out, "\nboard: protocol version 1\n");
  }

  std::fprintf(out, "\ninsertions: %zu\n", r.insertions.size());
  if (r.insertions.empty()) return;
  std::fprintf(out, "%3s %-7s %10s %8s %-28s %6s %5s %5s %5s %5s %-22s %6s %7s %7s %7s %7s %13s %13s\n", "#", "kind",
               "start s", "dur s", "outcome", "moves", "align", "ins", "retry", "learn", "zones L/R/E", "faults", "Fpeak",
               "Fmean", "Mpeak", "Mmean", "react p50/95", "ack p50/95");
  for (const auto& in : r.insertions) {
    char zones[40], react[32], ack[32];
    std::snprintf(zones, sizeof zones, "%llu/%llu/%llu", static_cast<unsigned long long>(in.zone_entries[1]),
                  static_cast<unsigned long long>(in.zone_entries[2]), static_cast<unsigned long long>(in.zone_entries[3]));
    std::snprintf(react, sizeof react, "%.1f/%.1f", in.wrench_to_correction.percentile(50) * 1e3,
                  in.wrench_to_correction.percentile(95) * 1e3);
    std::snprintf(ack, sizeof ack, "%.1f/%.1f", in.correction_to_ack.percentile(50) * 1e3, in.correction_to_ack.percentile(95) * 1e3);
    std::string faults;
    for (const auto& f : in.faults) faults += (faults.empty() ? "" : ",") + std::to_string(f.code);
    if (faults.empty()) faults = "-";
    std::fprintf(out, "%3d %-7s %10.3f %8.3f %-28.28s %6llu %5llu %5llu %5llu %5lld %-22s %6s %7.2f %7.2f %7.3f %7.3f %13s %13s\n",
                 in.number, in.kind.c_str(), static_cast<double>(in.start_ns - r.first_ns) * 1e-9,
                 static_cast<double>(in.end_ns - in.start_ns) * 1e-9, in.outcome.c_str(),
                 static_cast<unsigned long long>(in.motions), static_cast<unsigned long long>(in.alignment_motions()),
                 static_cast<unsigned long long>(in.motions_by_phase[1]), static_cast<unsigned long long>(in.retries),
                 static_cast<long long>(in.patterns_learned()), zones, faults.c_str(), in.force.max, in.force.mean(),
                 in.torque.max, in.torque.mean(), react, ack);
  }
  std::fprintf(out, "(forces in N, torques in N·m, Eqs. 3 and 4 of seed 000; latencies in ms; zones: entries into learning/recall/error recovery)\n");
}

// ---------------------------------------------------------------------------------------------
namespace {
void make_dir(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot create directory " + dir + ": " + std::strerror(errno));
  }
}
std::FILE* open_out(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::setvbuf(f, nullptr, _IOFBF, 1 << 16);
  return f;
}
}  // namespace

CsvWriter::CsvWriter(const std::string& dir, const Dbc& dbc, std::vector<std::string> file_names)
    : dir_(dir), dbc_(dbc), names_(std::move(file_names)), files_(dbc.messages.size(), nullptr) {
  make_dir(dir);
}
CsvWriter::~CsvWriter() {
  for (auto* f : all_) std::fclose(f);
}
std::FILE* CsvWriter::open(const std::string& name) {
  std::FILE* f = open_out(dir_ + "/" + name);
  all_.push_back(f);
  return f;
}
void CsvWriter::on_message(int m, const CaptureFrame& f, const double* v) {
  std::FILE*& out = files_[static_cast<std::size_t>(m)];
  const DbcMessage& msg = dbc_.messages[static_cast<std::size_t>(m)];
  if (out == nullptr) {
    out = open(names_.size() > static_cast<std::size_t>(m) ? names_[static_cast<std::size_t>(m)] : msg.name + ".csv");
    std::fprintf(out, "time_s,file,record");
    for (const auto& s : msg.signals) std::fprintf(out, ",%s", s.name.c_str());
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "%lld.%09lld,%u,%llu", static_cast<long long>(f.time_ns / 1000000000), static_cast<long long>(f.time_ns % 1000000000),
               f.source, static_cast<unsigned long long>(f.record));
  for (std::size_t i = 0; i < msg.signals.size(); ++i) {
    if (v[i] == v[i]) {
      std::fprintf(out, ",%.10g", v[i]);
    } else {
      std::fprintf(out, ",");  // not in this frame: an empty cell
    }
  }
  std::fprintf(out, "\n");
}
void CsvWriter::on_wrench(std::int64_t t, const double* f3, const double* m3, double tf, double tm, double merit) {
  if (wrench_ == nullptr) {
    wrench_ = open("wrench_totals.csv");
    std::fprintf(wrench_, "time_s,fx,fy,fz,mx,my,mz,total_force,total_torque,merit\n");
  }
  std::fprintf(wrench_, "%lld.%09lld,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n", static_cast<long long>(t / 1000000000),
               static_cast<long long>(t % 1000000000), f3[0], f3[1], f3[2], m3[0], m3[1], m3[2], tf, tm, merit);
}
void CsvWriter::finish(const AnalysisResult& r) {
  std::FILE* f = open("insertions.csv");
  std::fprintf(f, "number,kind,start_time,end_time,outcome,motions,alignment,insertion,retries,patterns_learned,"
                  "learning_entries,recall_entries,error_recovery_entries,faults,force_peak,force_mean,torque_peak,"
                  "torque_mean,merit_peak,reaction_p50_ms,ack_p50_ms\n");
  for (const auto& in : r.insertions) {
    std::string faults;
    for (const auto& x : in.faults) faults += (faults.empty() ? "" : " ") + std::to_string(x.code);
    std::fprintf(f, "%d,%s,%.6f,%.6f,\"%s\",%llu,%llu,%llu,%llu,%lld,%llu,%llu,%llu,\"%s\",%.4f,%.4f,%.5f,%.5f,%.4f,%.3f,%.3f\n",
                 in.number, in.kind.c_str(), secs(in.start_ns), secs(in.end_ns), in.outcome.c_str(),
                 static_cast<unsigned long long>(in.motions), static_cast<unsigned long long>(in.alignment_motions()),
                 static_cast<unsigned long long>(in.motions_by_phase[1]), static_cast<unsigned long long>(in.retries),
                 static_cast<long long>(in.patterns_learned()), static_cast<unsigned long long>(in.zone_entries[1]),
                 static_cast<unsigned long long>(in.zone_entries[2]), static_cast<unsigned long long>(in.zone_entries[3]),
                 faults.c_str(), in.force.max, in.force.mean(), in.torque.max, in.torque.mean(), in.merit.max,
                 in.wrench_to_correction.percentile(50) * 1e3, in.correction_to_ack.percentile(50) * 1e3);
  }
  flush();
}
void CsvWriter::flush() {
  for (auto* x : all_) {
    if (std::fflush(x) != 0) throw std::runtime_error("cannot write CSV files in " + dir_ + ": " + std::strerror(errno));
  }
}

// ---------------------------------------------------------------------------------------------
PlotWriter::PlotWriter(const std::string& dir) : dir_(dir) {
  make_dir(dir);
  wrench_ = open_out(dir + "/wrench.dat");
  zones_ = open_out(dir + "/zones.dat");
  path_ = open_out(dir + "/path.dat");
  std::fprintf(wrench_, "# t_s total_force_N total_torque_Nm merit\n");
  std::fprintf(zones_, "# t_start_s t_end_s zone\n");
  std::fprintf(path_, "# insertion x_mm y_mm (one block per insertion)\n");
}
PlotWriter::~PlotWriter() {
  for (std::FILE* f : {wrench_, zones_, path_}) {
    if (f != nullptr) std::fclose(f);
  }
}
double PlotWriter::t(std::int64_t ns) {
  if (!have_origin_) {
    have_origin_ = true;
    origin_ns_ = ns;
  }
  if (ns > last_t_) last_t_ = ns;
  return static_cast<double>(ns - origin_ns_) * 1e-9;
}
void PlotWriter::on_wrench(std::int64_t ns, const double*, const double*, double tf, double tm, double merit) {
  const double now = t(ns);
  if (wrench_rows_ > 0 && now - last_wrench_s_ > 0.25) std::fputs("\n", wrench_);  // no line across a silence
  last_wrench_s_ = now;
  std::fprintf(wrench_, "%.6f %.4f %.5f %.4f\n", now, tf, tm, merit);
  ++wrench_rows_;
}
void PlotWriter::on_zone(std::int64_t ns, int z) {
  const double now = t(ns);
  if (zone_ > 0 && zone_ < 4) {
    std::fprintf(zones_, "%.6f %.6f %d\n", t(zone_start_), now, zone_);
    ++zone_rows_[zone_];
  }
  zone_ = z;
  zone_start_ = ns;
}
void PlotWriter::on_motion(int n, std::int64_t ns, int p, int ph, double x, double y) {
  t(ns);
  if (n != path_insertion_) {
    if (path_insertion_ != 0) std::fprintf(path_, "\n\n");
    std::fprintf(path_, "%d 0 0\n", n);
    path_insertion_ = n;
    ++path_blocks_;
  }
  std::fprintf(path_, "%d %.4f %.4f\n", n, x * 1e-3, y * 1e-3);
  if (p >= 0 && p < 12 && ph >= 0 && ph < 4) ++motions_[p][ph];
}

std::vector<std::string> PlotWriter::finish(const AnalysisResult& r, const Dbc& dbc) {
  if (zone_ > 0 && zone_ < 4) {
    std::fprintf(zones_, "%.6f %.6f %d\n", t(zone_start_), t(last_t_), zone_);
    ++zone_rows_[zone_];
  }
  zone_ = -1;
  std::FILE* hist = open_out(dir_ + "/motions.dat");
  std::fprintf(hist, "# primitive alignment insertion exploration recovery\n");
  for (int p = 0; p < 12; ++p) {
    std::fprintf(hist, "%s %llu %llu %llu %llu\n", primitive_name(p), static_cast<unsigned long long>(motions_[p][0]),
                 static_cast<unsigned long long>(motions_[p][1]), static_cast<unsigned long long>(motions_[p][2]),
                 static_cast<unsigned long long>(motions_[p][3]));
  }
  std::fclose(hist);
  for (std::FILE*& f : {std::ref(wrench_), std::ref(zones_), std::ref(path_)}) {
    if (std::fflush(f) != 0) throw std::runtime_error("cannot write plot data in " + dir_);
    std::fclose(f);
    f = nullptr;
  }
  const std::string zn[4] = {"", zone_name(dbc, 1), zone_name(dbc, 2), zone_name(dbc, 3)};
  static const char* kZoneColour[4] = {"", "#2ca02c", "#1f77b4", "#d62728"};
  std::string zone_layers;
  for (int z = 1; z < 4; ++z) {
    if (zone_rows_[z] == 0) continue;
    zone_layers += "'zones.dat' using (($1+$2)/2):($3==" + std::to_string(z) + " ? 0 : NaN):(($2-$1)/2):(1e9) with boxxyerror fc rgb '" +
                   kZoneColour[z] + "' title '" + zn[z] + "', ";
  }
  std::string gp =
      "# Written by `ftskill capture --plots`; run `gnuplot plots.gp` in this folder to redraw.\n"
      "set terminal pngcairo size 1200,600 noenhanced\n"
      "set grid\nset key outside right\nset style fill transparent solid 0.3 noborder\n"
      "set xlabel 'time since the first frame plotted [s]'\n";
  const std::string empty = "set label 1 'no data in the capture' at graph 0.4, graph 0.5\nplot [0:1] [0:1] NaN notitle\nunset label 1\n";
  gp += "set output 'force_torque.png'\n"
        "set title 'Total force (seed 000 Eq. 3) and total torque (Eq. 4), zones shaded'\n"
        "set ylabel 'total force [N]'\nset y2label 'total torque [N m]'\nset ytics nomirror\nset y2tics\n"
        "set yrange [0:*]\nset y2range [0:*]\n";
  if (wrench_rows_ > 0) {
    gp += "plot " + zone_layers +
          "'wrench.dat' using 1:2 with lines lw 1 lc rgb '#000000' title 'total force', "
          "'wrench.dat' using 1:3 axes x1y2 with lines lw 1 lc rgb '#ff7f0e' title 'total torque'\n";
  } else {
    gp += empty;
  }
  gp += "unset y2tics\nunset y2label\nset ytics mirror\n"
        "set output 'merit.png'\n"
        "set title 'Merit figure F = sqrt(|f|^2 + S |m|^2), S = 100 with N and N m (seed 000 Eq. 2)'\n"
        "set ylabel 'F'\n";
  gp += wrench_rows_ > 0 ? "plot " + zone_layers + "'wrench.dat' using 1:4 with lines lw 1 lc rgb '#000000' title 'merit figure'\n" : empty;
  gp += "set output 'motions.png'\n"
        "set title 'Corrective motions per primitive'\nset xlabel 'primitive'\nset ylabel 'motions'\n"
        "set yrange [0:*]\nset style data histograms\nset style histogram rowstacked\n"
        "set style fill solid 0.8 border -1\nset boxwidth 0.7\n"
        "plot 'motions.dat' using 2:xtic(1) title 'alignment', '' using 3 title 'insertion', "
        "'' using 4 title 'exploration', '' using 5 title 'recovery'\n"
        "set style data lines\n"
        "set terminal pngcairo size 900,800 noenhanced\n"
        "set output 'xy_path.png'\n"
        "set title 'XY path rebuilt from the corrections (each insertion from its start)'\n"
        "set xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset xrange [*:*]\nset yrange [*:*]\nset size ratio -1\n";
  if (path_blocks_ > 0) {
    gp += "plot for [i=0:" + std::to_string(path_blocks_ - 1) +
          "] 'path.dat' index i using 2:3 with linespoints pt 7 ps 0.4 title sprintf('insertion %d', i+1)\n";
  } else {
    gp += empty;
  }
  std::FILE* script = open_out(dir_ + "/plots.gp");
  std::fputs(gp.c_str(), script);
  std::fclose(script);
  (void)r;
  const std::string cmd = "cd '" + dir_ + "' && gnuplot plots.gp 2> gnuplot.log";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(rc) + "); see " + dir_ +
                             "/gnuplot.log. --plots needs gnuplot with the pngcairo terminal (Debian: gnuplot-nox)");
  }
  return {dir_ + "/force_torque.png", dir_ + "/merit.png", dir_ + "/motions.png", dir_ + "/xy_path.png"};
}

// ---------------------------------------------------------------------------------------------
nlohmann::json dbc_json(const Dbc& protocol, const std::vector<Dbc>& bus) {
  nlohmann::json files = nlohmann::json::array();
  const auto one = [&](const Dbc& d, const char* role) {
    files.push_back({{"path", d.name}, {"role", role}, {"encoding", d.encoding}, {"messages", d.messages.size()},
                     {"warnings", d.warnings}});
  };
  one(protocol, "protocol");
  for (const auto& d : bus) one(d, "bus");
  return {{"files", files}};
}

nlohmann::json bus_json(const BusTraffic& bus, double duration_s) {
  nlohmann::json j;
  j["frames"] = bus.frames();
  nlohmann::json clashes = nlohmann::json::array();
  for (const auto& c : bus.clashes()) {
    clashes.push_back({{"id", hex_id(c.id, c.extended)},
                       {"kept", {{"file", c.kept_file}, {"message", c.kept_message}}},
                       {"dropped", {{"file", c.dropped_file}, {"message", c.dropped_message}}}});
  }
  j["clashes"] = clashes;
  nlohmann::json msgs = nlohmann::json::object();
  const Dbc& d = bus.messages();
  for (std::size_t i = 0; i < d.messages.size(); ++i) {
    const DbcMessage& m = d.messages[i];
    const BusMessageTally& t = bus.tallies()[i];
    if (t.frames == 0) continue;
    nlohmann::json e;
    e["id"] = hex_id(m.id, m.extended);
    e["file"] = bus.files()[bus.file_of(i)];
    e["frames"] = t.frames;
    e["rate_hz"] = duration_s > 0 ? static_cast<double>(t.frames) / duration_s : 0.0;
    e["wrong_length"] = t.wrong_length;
    e["remote"] = t.remote;
    nlohmann::json sigs = nlohmann::json::object();
    for (std::size_t k = 0; k < m.signals.size(); ++k) {
      const SignalTally& s = t.signals[k];
      nlohmann::json x = {{"unit", m.signals[k].unit}, {"count", s.count}};
      if (s.count > 0) {
        x["min"] = s.min;
        x["max"] = s.max;
        x["mean"] = s.mean();
        x["last"] = s.last;
        if (const char* text = m.signals[k].value_name(s.last_raw)) x["last_text"] = text;
      }
      sigs[m.signals[k].name] = x;
    }
    e["signals"] = sigs;
    const std::string key = msgs.contains(m.name) ? m.name + "@" + hex_id(m.id, m.extended) : m.name;
    msgs[key] = e;
  }
  j["messages"] = msgs;
  return j;
}

void write_bus_table(std::FILE* out, const BusTraffic& bus, double duration_s) {
  const Dbc& d = bus.messages();
  std::fprintf(out, "bus: %llu frames of other nodes decoded with %zu DBC file(s)\n",
               static_cast<unsigned long long>(bus.frames()), bus.files().size());
  std::fprintf(out, "message                  id         file                 frames    rate/s  badlen remote\n");
  std::size_t shown = 0;
  for (std::size_t i = 0; i < d.messages.size(); ++i) {
    const BusMessageTally& t = bus.tallies()[i];
    if (t.frames == 0) continue;
    if (++shown > 60) {
      std::fprintf(out, "  ... (every message in --json)\n");
      break;
    }
    std::string file = bus.files()[bus.file_of(i)];
    const auto slash = file.find_last_of('/');
    if (slash != std::string::npos) file = file.substr(slash + 1);
    std::fprintf(out, "%-24s %-10s %-20s %7llu %9.1f %7llu %6llu\n", d.messages[i].name.c_str(),
                 hex_id(d.messages[i].id, d.messages[i].extended).c_str(), file.c_str(),
                 static_cast<unsigned long long>(t.frames), duration_s > 0 ? static_cast<double>(t.frames) / duration_s : 0.0,
                 static_cast<unsigned long long>(t.wrong_length), static_cast<unsigned long long>(t.remote));
  }
  for (const auto& c : bus.clashes()) {
    std::fprintf(out, "  clash: %s %s in %s is %s of %s, which wins\n", hex_id(c.id, c.extended).c_str(),
                 c.dropped_message.c_str(), c.dropped_file.c_str(), c.kept_message.c_str(), c.kept_file.c_str());
  }
}

std::vector<std::string> bus_csv_names(const BusTraffic& bus, const Dbc& protocol) {
  std::set<std::string> taken = {"wrench_totals", "insertions"};
  for (const auto& m : protocol.messages) taken.insert(m.name);
  std::vector<std::string> names;
  for (const auto& m : bus.messages().messages) {
    std::string n = m.name;
    if (!taken.insert(n).second) n += "_" + hex_id(m.id, m.extended);
    names.push_back(n + ".csv");
  }
  return names;
}

}  // namespace ftskill::capture
