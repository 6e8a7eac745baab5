// ports/linux/capture/session_analysis.cpp — see session_analysis.hpp.
#include "capture/session_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "proto/e2e.hpp"

namespace ftskill::capture {
namespace {

constexpr double kNsToS = 1e-9;
const double kLogStep = std::log(1.02);

// FT_STATUS Mode, ROBOT_COMMAND Command, FT_STOP Reason codes (docs/can-protocol.md).
constexpr int kModeIdle = 0, kModeAcquiring = 1, kModeInserting = 2, kModeStopped = 4, kModeFault = 5;
constexpr int kCommandAcquire = 1, kCommandInsert = 2, kCommandMonitor = 3, kCommandStop = 4;
constexpr int kReasonComplete = 1;             // insertion complete
constexpr int kReasonAcquisitionComplete = 8;  // protocol version 2
constexpr std::int64_t kFaultAfterStopNs = 1000000000;  // 1 s

std::string fmt_ms(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", s * 1e3);
  return b;
}

}  // namespace

void LatencyStats::add(double seconds) {
  stats.add(seconds);
  int i = 0;
  if (seconds > 1e-6) i = static_cast<int>(std::log(seconds / 1e-6) / kLogStep);
  if (i < 0) i = 0;
  if (i >= kBuckets) i = kBuckets - 1;
  ++buckets[static_cast<std::size_t>(i)];
}

double LatencyStats::percentile(double p) const {
  if (stats.count == 0) return 0.0;
  const double want = p / 100.0 * static_cast<double>(stats.count);
  double seen = 0.0;
  for (int i = 0; i < kBuckets; ++i) {
    seen += buckets[static_cast<std::size_t>(i)];
    if (seen >= want && buckets[static_cast<std::size_t>(i)] > 0) {
      const double mid = 1e-6 * std::exp((i + 0.5) * kLogStep);
      return std::fmin(std::fmax(mid, stats.min), stats.max);
    }
  }
  return stats.max;
}

bool Insertion::failed() const {
  return outcome != "complete" && outcome != "unfinished" && outcome != "robot command" && outcome != "superseded";
}

std::uint64_t AnalysisResult::error_count() const {
  std::uint64_t n = error_frames + heartbeat_gaps;
  for (const auto& e : e2e) n += e.crc_failures + e.counter_gaps + e.repeats + e.invalid_counter;
  for (const auto& m : by_message) n += m.wrong_length + m.remote;
  return n;
}

SessionAnalysis::SessionAnalysis(const Dbc& dbc, const AnalysisOptions& options, AnalysisObserver* observer,
                                 ForeignFrameSink* foreign)
    : dbc_(dbc), opt_(options), obs_(observer), foreign_(foreign) {
  r_.by_message.resize(dbc.messages.size());
  r_.e2e.resize(dbc.messages.size());
  e2e_state_.resize(dbc.messages.size());
  std::size_t max_signals = 1;
  const std::int64_t shift = opt_.node_id - 1;
  std_index_.assign(0x800, -1);
  for (std::size_t i = 0; i < dbc.messages.size(); ++i) {
    const DbcMessage& m = dbc.messages[i];
    if (m.signals.size() > max_signals) max_signals = m.signals.size();
    // E2E protects classic frames of 2..8 bytes (proto::e2e_crc's contract).
    e2e_state_[i].protect = m.signal_index("Crc") >= 0 && m.signal_index("Counter") >= 0 && m.length >= 2 && m.length <= 8;
    const std::int64_t id = static_cast<std::int64_t>(m.id) + shift;
    if (!m.extended && id >= 0 && id < 0x800) std_index_[static_cast<std::size_t>(id)] = static_cast<std::int16_t>(i);
  }
  values_.assign(max_signals, 0.0);
  // Looked up once: a string key per frame cost an allocation per frame.
  version_one_length_.assign(dbc.messages.size(), 0);
  for (std::size_t i = 0; i < dbc.messages.size(); ++i) {
    const auto v1 = dbc.messages[i].attributes.find("VersionOneLength");
    if (v1 != dbc.messages[i].attributes.end()) version_one_length_[i] = std::atoi(v1->second.c_str());
  }
  command_ = role("ROBOT_COMMAND", {"Command", "Option", "Argument"});
  motion_ = role("FT_MOTION", {"Primitive", "Phase", "Step", "Sequence"});
  ack_ = role("ROBOT_MOTION_ACK", {"Sequence", "Result"});
  stop_ = role("FT_STOP", {"Reason", "FaultCode", "LastSequence"});
  status_ = role("FT_STATUS", {"Mode", "Zone", "Progress", "PkbCount", "EkbCount", "FaultBits"});
  // FT_PROGRESS is newer than the rest: a DBC without it is no reason for a note.
  const auto is_progress = [](const DbcMessage& m) { return m.name == "FT_PROGRESS"; };
  if (std::any_of(dbc.messages.begin(), dbc.messages.end(), is_progress)) {
    progress_ = role("FT_PROGRESS", {"Motions", "AlignmentMotions", "PatternsLearned", "ZMinusMotions"});
  }
  // FT_MONITOR is version 2's: quietly absent from an older DBC.
  const auto is_monitor = [](const DbcMessage& m) { return m.name == "FT_MONITOR"; };
  if (std::any_of(dbc.messages.begin(), dbc.messages.end(), is_monitor)) {
    monitor_ = role("FT_MONITOR", {"Monitor", "Flags", "UnitX", "UnitY", "Label"});
  }
  force_ = role("FT_WRENCH_FORCE", {"Fx", "Fy", "Fz", "Sample"});
  torque_ = role("FT_WRENCH_TORQUE", {"Mx", "My", "Mz", "Sample"});
  fault_ = role("FT_FAULT", {"EmcyCode", "ErrorRegister", "FaultCode", "FaultData"});
  const auto hb_role = [&](Heartbeat& hb, const char* name, double timeout) {
    for (std::size_t i = 0; i < dbc.messages.size(); ++i) {
      if (dbc.messages[i].name != name) continue;
      hb.msg = static_cast<int>(i);
      hb.timeout_s = timeout;
      if (hb.timeout_s <= 0.0) {
        const auto it = dbc.messages[i].attributes.find("GenMsgCycleTime");
        const double cycle = it == dbc.messages[i].attributes.end() ? 0.0 : std::atof(it->second.c_str());
        hb.timeout_s = cycle > 0 ? 2.0 * cycle * 1e-3 : 0.2;
      }
    }
    if (hb.msg < 0) r_.notes.push_back(std::string("the DBC has no ") + name + ": its gaps are not checked");
  };
  hb_role(robot_hb_, "ROBOT_HEARTBEAT", opt_.robot_heartbeat_timeout_s);
  hb_role(board_hb_, "FT_HEARTBEAT", opt_.board_heartbeat_timeout_s);
  // Version 2's announcement, quietly absent from a version-1 DBC.
  if (board_hb_.msg >= 0) {
    const DbcMessage& hb = dbc_.messages[static_cast<std::size_t>(board_hb_.msg)];
    const char* names[] = {"ProtocolVersion", "Strategy", "Monitors", "Configuration"};
    bool all = true;
    for (std::size_t k = 0; k < 4; ++k) {
      announced_.sig[k] = hb.signal_index(names[k]);
      all = all && announced_.sig[k] >= 0;
    }
    announced_.msg = all ? board_hb_.msg : -1;
  }
}

SessionAnalysis::Role SessionAnalysis::role(const char* message, std::initializer_list<const char*> names) {
  Role r;
  for (std::size_t i = 0; i < dbc_.messages.size(); ++i) {
    if (dbc_.messages[i].name == message) r.msg = static_cast<int>(i);
  }
  if (r.msg < 0) {
    r_.notes.push_back(std::string("the DBC has no ") + message + ": the reconstruction does without it");
    return r;
  }
  const DbcMessage& m = dbc_.messages[static_cast<std::size_t>(r.msg)];
  int k = 0;
  for (const char* n : names) {
    r.sig[static_cast<std::size_t>(k)] = m.signal_index(n);
    if (r.sig[static_cast<std::size_t>(k)] < 0) {
      r_.notes.push_back(std::string("the DBC's ") + message + " has no signal " + n + ": the reconstruction does without it");
      r.msg = -1;
    }
    ++k;
  }
  return r;
}

double SessionAnalysis::value(const Role& r, int k, const CaptureFrame& f) const {
  const DbcMessage& m = dbc_.messages[static_cast<std::size_t>(r.msg)];
  return m.signals[static_cast<std::size_t>(r.sig[static_cast<std::size_t>(k)])].decode(f.data, f.len);
}

std::string SessionAnalysis::value_name(const Role& r, int k, double v) const {
  const DbcMessage& m = dbc_.messages[static_cast<std::size_t>(r.msg)];
  const DbcSignal& s = m.signals[static_cast<std::size_t>(r.sig[static_cast<std::size_t>(k)])];
  const char* n = s.value_name(static_cast<std::int64_t>(std::llround((v - s.offset) / s.factor)));
  return n ? n : std::to_string(static_cast<long long>(std::llround(v)));
}

void SessionAnalysis::event(std::int64_t t, const char* kind, std::string message, const CaptureFrame& f) {
  ++r_.events_total;
  if (r_.events.size() < kKeptEvents) r_.events.push_back({t, kind, std::move(message), f.source, f.record});
}

void SessionAnalysis::add(const CaptureFrame& f) {
  if (r_.frames == 0) r_.first_ns = f.time_ns;
  ++r_.frames;
  if (f.time_ns > r_.last_ns || r_.frames == 1) r_.last_ns = f.time_ns;
  if (f.fd) ++r_.fd_frames;
  if (f.kind == FrameKind::kError) {
    ++r_.error_frames;
    bus_error(f);
    return;
  }
  int mi = -1;
  if (!f.extended) {
    mi = std_index_[f.id & 0x7FFu];
  } else {
    const int j = dbc_.index_of(f.id - static_cast<std::uint32_t>(opt_.node_id - 1), true);
    mi = j;
  }
  if (f.kind == FrameKind::kRemote) ++r_.remote_frames;
  else ++r_.data_frames;
  if (mi < 0) {
    if (foreign_ != nullptr && foreign_->on_foreign_frame(f)) return;
    ++r_.unknown_frames;
    const std::uint32_t key = f.id | (f.extended ? 0x80000000u : 0u);
    auto it = r_.unknown_ids.find(key);
    if (it != r_.unknown_ids.end()) ++it->second;
    else if (r_.unknown_ids.size() < 256) r_.unknown_ids.emplace(key, 1);
    else ++r_.unknown_ids_overflow;
    return;
  }
  const DbcMessage& m = dbc_.messages[static_cast<std::size_t>(mi)];
  MessageTally& tally = r_.by_message[static_cast<std::size_t>(mi)];
  if (tally.frames == 0) tally.first_ns = f.time_ns;
  ++tally.frames;
  tally.last_ns = f.time_ns;
  if (f.kind == FrameKind::kRemote) {
    ++tally.remote;
    event(f.time_ns, "remote_frame", "remote frame with the id of " + m.name, f);
    return;
  }
  // A message the DBC gives a version-1 length too (VersionOneLength: FT_HEARTBEAT's 4 bytes)
  // takes both; the signals past a version-1 frame's end are absent.
  const int v1 = version_one_length_[static_cast<std::size_t>(mi)];
  const bool v1_length = v1 > 0 && f.len == v1;
  if (f.len != m.length && !v1_length) {
    ++tally.wrong_length;
    event(f.time_ns, "wrong_length",
          m.name + " with " + std::to_string(f.len) + " bytes, the DBC says " + std::to_string(m.length), f);
    return;
  }
  if (robot_hb_.msg == mi) heartbeat(robot_hb_, f);
  if (board_hb_.msg == mi) {
    heartbeat(board_hb_, f);
    on_board_heartbeat(f);
  }
  const bool accepted = !e2e_state_[static_cast<std::size_t>(mi)].protect || check_e2e(mi, f);
  if (opt_.decode_every_signal && obs_ != nullptr) {
    // A signal the frame does not carry (another command's `mN`, past a version-1 frame's end) is NaN.
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const bool here = m.present(i, f.data, f.len) && m.signals[i].fits(f.len);
      values_[i] = here ? m.signals[i].decode(f.data, f.len) : std::nan("");
    }
    obs_->on_message(mi, f, values_.data());
  }
  if (!accepted) return;
  if (mi == force_.msg) on_wrench(f, true);
  else if (mi == torque_.msg) on_wrench(f, false);
  else if (mi == status_.msg) on_status(f);
  else if (mi == progress_.msg) on_progress(f);
  else if (mi == monitor_.msg) on_monitor(f);
  else if (mi == motion_.msg) on_motion(f);
  else if (mi == ack_.msg) on_ack(f);
  else if (mi == command_.msg) on_command(f);
  else if (mi == stop_.msg) on_stop(f);
  else if (mi == fault_.msg) on_fault(f);
}

bool SessionAnalysis::check_e2e(int mi, const CaptureFrame& f) {
  E2eTally& t = r_.e2e[static_cast<std::size_t>(mi)];
  E2eState& s = e2e_state_[static_cast<std::size_t>(mi)];
  const std::string& name = dbc_.messages[static_cast<std::size_t>(mi)].name;
  ++t.checked;
  // The board's own E2E check (docs/can-protocol.md), on a length the DBC and the frame agree on.
  const std::uint8_t crc = proto::e2e_crc(static_cast<std::uint16_t>(f.id), f.data, f.len);
  if (crc != f.data[0]) {
    ++t.crc_failures;
    char b[96];
    std::snprintf(b, sizeof b, "%s CRC 0x%02X, expected 0x%02X", name.c_str(), f.data[0], crc);
    event(f.time_ns, "e2e_crc", b, f);
    return false;
  }
  const std::uint8_t counter = f.data[1] & 0x0Fu;
  if (counter > 14) {
    ++t.invalid_counter;
    event(f.time_ns, "e2e_invalid_counter", name + " counter 15 (counters run 0..14)", f);
    return false;
  }
  bool ok = true;
  if (s.seen) {
    const int delta = (counter - s.last + 15) % 15;
    if (delta == 0) {
      ++t.repeats;
      event(f.time_ns, "e2e_repeat", name + " counter " + std::to_string(counter) + " repeated", f);
      ok = false;
    } else if (delta > 1) {
      ++t.counter_gaps;
      t.frames_lost += static_cast<std::uint64_t>(delta - 1);
      event(f.time_ns, "e2e_counter_gap",
            name + " counter " + std::to_string(s.last) + " -> " + std::to_string(counter) + " (" +
                std::to_string(delta - 1) + " lost)",
            f);
    }
  }
  s.seen = true;
  s.last = counter;
  return ok;
}

void SessionAnalysis::bus_error(const CaptureFrame& f) {
  static const struct {
    std::uint32_t bit;
    const char* name;
  } kClasses[] = {{error_class::kTxTimeout, "tx_timeout"},     {error_class::kLostArbitration, "lost_arbitration"},
                  {error_class::kController, "controller"},    {error_class::kProtocol, "protocol_violation"},
                  {error_class::kTransceiver, "transceiver"},  {error_class::kNoAck, "no_ack"},
                  {error_class::kBusOff, "bus_off"},           {error_class::kBusError, "bus_error"},
                  {error_class::kRestarted, "restarted"}};
  std::string what;
  for (const auto& c : kClasses) {
    if (f.id & c.bit) {
      ++r_.bus_errors[c.name];
      what += what.empty() ? c.name : std::string(", ") + c.name;
    }
  }
  if ((f.id & error_class::kController) && f.len > 1) {
    static const char* kCtrl[] = {"rx_overflow", "tx_overflow", "rx_warning", "tx_warning",
                                  "rx_passive",  "tx_passive",  "back_to_active"};
    for (int b = 0; b < 7; ++b) {
      if (f.data[1] & (1u << b)) {
        ++r_.bus_errors[std::string("controller_") + kCtrl[b]];
        what += std::string(" ") + kCtrl[b];
      }
    }
  }
  if (what.empty()) {
    ++r_.bus_errors["unspecified"];
    what = "unspecified";
  }
  event(f.time_ns, "bus_error", "error frame: " + what, f);
}

void SessionAnalysis::on_board_heartbeat(const CaptureFrame& f) {
  BoardAnnouncement& b = r_.board;
  const DbcMessage& m = dbc_.messages[static_cast<std::size_t>(board_hb_.msg)];
  if (announced_.msg < 0 || f.len < m.length) {  // a version-1 heartbeat (or DBC)
    b.protocol_version = 1;
    return;
  }
  b.protocol_version = static_cast<int>(value(announced_, 0, f));
  const std::string strategy = value_name(announced_, 1, value(announced_, 1, f));
  if (!b.strategy.empty() && strategy != b.strategy) ++b.strategy_changes;
  b.strategy = strategy;
  b.monitors = static_cast<int>(value(announced_, 2, f));
  b.configuration = value_name(announced_, 3, value(announced_, 3, f));
}

void SessionAnalysis::heartbeat(Heartbeat& hb, const CaptureFrame& f) {
  if (hb.seen) {
    const double gap = static_cast<double>(f.time_ns - hb.last_ns) * kNsToS;
    if (gap > hb.timeout_s) {
      ++r_.heartbeat_gaps;
      event(hb.last_ns, "heartbeat_gap",
            dbc_.messages[static_cast<std::size_t>(hb.msg)].name + " silent for " + fmt_ms(gap) + " (timeout " +
                fmt_ms(hb.timeout_s) + ")",
            f);
    }
  }
  hb.seen = true;
  hb.last_ns = f.time_ns;
}

Insertion& SessionAnalysis::open(const char* kind, std::int64_t t, const char* reason) {
  if (cur_ >= 0) close(t, "superseded");
  Insertion ins;
  ins.number = static_cast<int>(r_.insertions.size()) + 1;
  ins.kind = kind;
  ins.start_ns = t;
  ins.end_ns = t;
  ins.start_reason = reason;
  ins.started_by_command = std::string(reason) == "command";
  r_.insertions.push_back(std::move(ins));
  cur_ = static_cast<int>(r_.insertions.size()) - 1;
  pending_wrench_ = 0;
  pending_wrench_sum_s_ = 0.0;
  outstanding_.clear();
  last_sequence_ = -1;
  last_status_ns_ = t;
  cur_saw_active_ = false;
  return r_.insertions.back();
}

void SessionAnalysis::close(std::int64_t t, const std::string& outcome) {
  if (cur_ < 0) return;
  Insertion& ins = r_.insertions[static_cast<std::size_t>(cur_)];
  ins.end_ns = t;
  ins.outcome = outcome;
  if (last_zone_ >= 0 && last_zone_ < 4) ins.zone_time_s[static_cast<std::size_t>(last_zone_)] += static_cast<double>(t - last_status_ns_) * kNsToS;
  ins.unacknowledged += outstanding_.size();
  outstanding_.clear();
  last_closed_ = cur_;
  cur_ = -1;
  status_latched_ = true;
}

void SessionAnalysis::on_command(const CaptureFrame& f) {
  const int cmd = static_cast<int>(value(command_, 0, f));
  if (cmd == kCommandInsert || cmd == kCommandAcquire) {
    Insertion& ins = open(cmd == kCommandInsert ? "insert" : "acquire", f.time_ns, "command");
    ins.option = static_cast<int>(value(command_, 1, f));
    ins.target_depth_um = value(command_, 2, f);
    status_latched_ = false;
  } else if (cmd == kCommandMonitor && cur_ >= 0) {
    close(f.time_ns, "superseded");
  } else if (cmd == kCommandStop && cur_ >= 0) {
    r_.insertions[static_cast<std::size_t>(cur_)].end_ns = f.time_ns;  // FT_STOP follows and closes it
  }
}

void SessionAnalysis::on_motion(const CaptureFrame& f) {
  const int primitive = static_cast<int>(value(motion_, 0, f));
  const int phase = static_cast<int>(value(motion_, 1, f));
  if (cur_ < 0) {
    if (status_latched_) return;  // a straggler after the stop
    open(phase == 2 ? "acquire" : "insert", f.time_ns, "motion");
  }
  Insertion& ins = r_.insertions[static_cast<std::size_t>(cur_)];
  ins.end_ns = f.time_ns;
  const int seq = static_cast<int>(value(motion_, 3, f));
  outstanding_[static_cast<unsigned>(seq)] = f.time_ns;
  if (outstanding_.size() > 64) outstanding_.erase(outstanding_.begin());
  if (seq == last_sequence_) {
    ++ins.retries;
    return;
  }
  last_sequence_ = seq;
  ++ins.motions;
  if (primitive >= 0 && primitive < 12) ++ins.motions_by_primitive[static_cast<std::size_t>(primitive)];
  if (phase >= 0 && phase < 4) ++ins.motions_by_phase[static_cast<std::size_t>(phase)];
  if (have_wrench_ && last_wrench_ns_ >= ins.start_ns) {
    ins.wrench_to_correction.add(static_cast<double>(f.time_ns - last_wrench_ns_) * kNsToS);
  }
  if (pending_wrench_ > 0) {
    // every wrench frame since the last correction, without keeping them: sum(t - ti) = n t - sum ti
    const double t = static_cast<double>(f.time_ns - pending_first_ns_) * kNsToS;
    RunningStats& s = ins.every_wrench_to_correction;
    const double sum = static_cast<double>(pending_wrench_) * t - pending_wrench_sum_s_;
    const double newest = static_cast<double>(f.time_ns - last_wrench_ns_) * kNsToS;
    if (s.count == 0 || newest < s.min) s.min = newest;
    if (s.count == 0 || t > s.max) s.max = t;
    s.count += pending_wrench_;
    s.sum += sum;
    pending_wrench_ = 0;
    pending_wrench_sum_s_ = 0.0;
  }
  const double step = value(motion_, 2, f);
  static const double kDir[12][4] = {{1, 0, 0, 0},  {-1, 0, 0, 0}, {0, 1, 0, 0},  {0, -1, 0, 0},
                                     {0, 0, 1, 0},  {0, 0, -1, 0}, {0, 0, 0, 1},  {0, 0, 0, -1},
                                     {1, 1, 0, 0},  {1, -1, 0, 0}, {-1, 1, 0, 0}, {-1, -1, 0, 0}};
  if (primitive >= 0 && primitive < 12) {
    const double* d = kDir[primitive];
    ins.x_um += d[0] * step;
    ins.y_um += d[1] * step;
    ins.z_um += d[2] * step;
    ins.rz_mdeg += d[3] * step;
  }
  if (obs_ != nullptr) obs_->on_motion(ins.number, f.time_ns, primitive, phase, ins.x_um, ins.y_um);
}

void SessionAnalysis::on_ack(const CaptureFrame& f) {
  if (cur_ < 0) return;
  Insertion& ins = r_.insertions[static_cast<std::size_t>(cur_)];
  const auto seq = static_cast<unsigned>(value(ack_, 0, f));
  const int result = static_cast<int>(value(ack_, 1, f));
  const auto it = outstanding_.find(seq);
  if (it == outstanding_.end()) {
    event(f.time_ns, "unmatched_ack", "ROBOT_MOTION_ACK for sequence " + std::to_string(seq) + " that is not outstanding", f);
    return;
  }
  ins.correction_to_ack.add(static_cast<double>(f.time_ns - it->second) * kNsToS);
  outstanding_.erase(it);
  if (result == 0) ++ins.acks_done;
  else ++ins.acks_failed;
}

void SessionAnalysis::on_stop(const CaptureFrame& f) {
  const int reason = static_cast<int>(value(stop_, 0, f));
  if (cur_ < 0) return;
  Insertion& ins = r_.insertions[static_cast<std::size_t>(cur_)];
  ins.stop_reason = reason;
  // A run that ended as asked is "complete", whichever frame said so (version 1 boards end an
  // acquisition with FT_STATUS only; version 2 with FT_STOP "acquisition complete").
  const bool complete = reason == kReasonComplete || reason == kReasonAcquisitionComplete;
  std::string outcome = complete ? "complete" : value_name(stop_, 0, reason);
  const int code = static_cast<int>(value(stop_, 1, f));
  if (!complete && code != 0 && value_name(stop_, 1, code) != outcome) {
    outcome += " (" + value_name(stop_, 1, code) + ")";
  }
  close(f.time_ns, outcome);
}

void SessionAnalysis::on_status(const CaptureFrame& f) {
  const int mode = static_cast<int>(value(status_, 0, f));
  const int zone = static_cast<int>(value(status_, 1, f));
  if (zone != last_zone_ && obs_ != nullptr) obs_->on_zone(f.time_ns, zone);
  if (status_latched_ && mode != kModeInserting && mode != kModeAcquiring) status_latched_ = false;
  if (cur_ < 0 && !status_latched_ && (mode == kModeInserting || mode == kModeAcquiring)) {
    open(mode == kModeInserting ? "insert" : "acquire", f.time_ns, "status");
  }
  if (cur_ >= 0) {
    Insertion& ins = r_.insertions[static_cast<std::size_t>(cur_)];
    const unsigned pkb = static_cast<unsigned>(value(status_, 3, f));
    const unsigned ekb = static_cast<unsigned>(value(status_, 4, f));
    if (!ins.have_kb) {
      ins.have_kb = true;
      ins.pkb_first = pkb;
      ins.ekb_first = ekb;
    }
    ins.pkb_last = pkb;
    ins.ekb_last = ekb;
    ins.progress_max = std::fmax(ins.progress_max, value(status_, 2, f));
    ins.fault_bits |= static_cast<unsigned>(value(status_, 5, f));
    if (last_zone_ >= 0 && last_zone_ < 4 && f.time_ns >= last_status_ns_) {
      ins.zone_time_s[static_cast<std::size_t>(last_zone_)] += static_cast<double>(f.time_ns - last_status_ns_) * kNsToS;
    }
    if (zone >= 0 && zone < 4 && (zone != last_zone_ || ins.zone_sequence.empty())) {
      if (zone != 0) ++ins.zone_entries[static_cast<std::size_t>(zone)];
      if (ins.zone_sequence.size() < kKeptEvents) ins.zone_sequence.push_back(zone);
    }
    ins.end_ns = f.time_ns;
    const bool active = (ins.kind == "insert") ? mode == kModeInserting : mode == kModeAcquiring;
    if (active) cur_saw_active_ = true;
    if (!active && cur_saw_active_) {
      close(f.time_ns, mode == kModeFault ? "fault" : mode == kModeIdle ? "complete" : mode == kModeStopped ? "stopped" : value_name(status_, 0, mode));
    }
  }
  last_status_ns_ = f.time_ns;
  last_zone_ = zone;
  last_mode_ = mode;
}

void SessionAnalysis::on_progress(const CaptureFrame& f) {
  const int target = cur_ >= 0 ? cur_ : last_closed_;
  if (target < 0) return;
  Insertion& ins = r_.insertions[static_cast<std::size_t>(target)];
  if (ins.kind != "insert") return;
  ins.have_progress = true;
  ins.board_motions = static_cast<unsigned>(value(progress_, 0, f));
  ins.board_alignment = static_cast<unsigned>(value(progress_, 1, f));
  ins.board_learned = static_cast<unsigned>(value(progress_, 2, f));
  ins.board_z_minus = static_cast<unsigned>(value(progress_, 3, f));
}

void SessionAnalysis::on_monitor(const CaptureFrame& f) {
  if (cur_ < 0 || value(monitor_, 0, f) != 0) return;  // the contact-state map's, inside an insertion
  Insertion& ins = r_.insertions[static_cast<std::size_t>(cur_)];
  const auto flags = static_cast<unsigned>(value(monitor_, 1, f));
  ++ins.monitor_reports;
  const bool contact = (flags & 0x08u) != 0, state = (flags & 0x02u) != 0;
  if (contact) ++ins.monitor_in_contact;
  if ((flags & 0x01u) != 0) ++ins.monitor_unknown;
  if (state && !ins.monitor_unknown_state) ++ins.monitor_unknown_states;
  ins.monitor_unknown_state = state;
  if (!contact || ins.monitor_trace.size() >= kKeptEvents) return;
  const int label = static_cast<int>(value(monitor_, 4, f));
  const std::array<int, 3> unit{static_cast<int>(value(monitor_, 2, f)), static_cast<int>(value(monitor_, 3, f)),
                                label == 255 ? -1 : label};
  if (ins.monitor_trace.empty() || ins.monitor_trace.back() != unit) ins.monitor_trace.push_back(unit);
}

void SessionAnalysis::on_wrench(const CaptureFrame& f, bool force) {
  double* v = force ? f_ : m_;
  const Role& r = force ? force_ : torque_;
  for (int i = 0; i < 3; ++i) v[i] = value(r, i, f);
  const int sample = static_cast<int>(value(r, 3, f));
  (force ? force_sample_ : torque_sample_) = sample;
  have_wrench_ = true;
  last_wrench_ns_ = f.time_ns;
  const double total = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);  // seed 000 Eq. (3) / (4)
  Insertion* ins = cur_ >= 0 ? &r_.insertions[static_cast<std::size_t>(cur_)] : nullptr;
  if (ins != nullptr) {
    (force ? ins->force : ins->torque).add(total);
    if (pending_wrench_ == 0) pending_first_ns_ = f.time_ns;
    ++pending_wrench_;
    pending_wrench_sum_s_ += static_cast<double>(f.time_ns - pending_first_ns_) * kNsToS;
  }
  if (force_sample_ == torque_sample_) {
    const double tf = std::sqrt(f_[0] * f_[0] + f_[1] * f_[1] + f_[2] * f_[2]);
    const double tm2 = m_[0] * m_[0] + m_[1] * m_[1] + m_[2] * m_[2];
    const double merit = std::sqrt(tf * tf + opt_.torque_scale * tm2);  // seed 000 Eq. (2); S: docs/conventions.md, "Merit figure"
    if (ins != nullptr) ins->merit.add(merit);
    if (obs_ != nullptr) obs_->on_wrench(f.time_ns, f_, m_, tf, std::sqrt(tm2), merit);
    force_sample_ = -1;
    torque_sample_ = -2;
  }
}

void SessionAnalysis::on_fault(const CaptureFrame& f) {
  CapturedFault fr;
  fr.time_ns = f.time_ns;
  fr.emcy = static_cast<unsigned>(value(fault_, 0, f));
  fr.code = static_cast<unsigned>(value(fault_, 2, f));
  fr.data = static_cast<std::uint64_t>(value(fault_, 3, f));
  fr.name = value_name(fault_, 2, fr.code);
  if (fr.code == 4) ++r_.bus_errors["bus_off_reported_by_board"];
  ++r_.faults_total;
  if (r_.faults.size() < kKeptEvents) r_.faults.push_back(fr);
  // The board sends FT_FAULT after the FT_STOP a fault causes (docs/can-protocol.md): a fault just
  // after an insertion closed belongs to it.
  Insertion* ins = nullptr;
  if (cur_ >= 0) {
    ins = &r_.insertions[static_cast<std::size_t>(cur_)];
  } else if (!r_.insertions.empty() && f.time_ns - r_.insertions.back().end_ns <= kFaultAfterStopNs) {
    ins = &r_.insertions.back();
  }
  if (ins != nullptr && ins->faults.size() < kKeptEvents) ins->faults.push_back(fr);
}

void SessionAnalysis::finish() {
  // A heartbeat that stops for good leaves no gap between two frames: compare with the capture's end.
  for (Heartbeat* hb : {&robot_hb_, &board_hb_}) {
    const double silent = static_cast<double>(r_.last_ns - hb->last_ns) * kNsToS;
    if (hb->seen && silent > hb->timeout_s) {
      ++r_.heartbeat_gaps;
      ++r_.events_total;
      if (r_.events.size() < kKeptEvents) {
        r_.events.push_back({hb->last_ns, "heartbeat_gap",
                             dbc_.messages[static_cast<std::size_t>(hb->msg)].name + " silent for the last " +
                                 fmt_ms(silent) + " of the capture (timeout " + fmt_ms(hb->timeout_s) + ")",
                             0, 0});
      }
    }
  }
  if (cur_ >= 0) {
    const std::int64_t end = r_.insertions[static_cast<std::size_t>(cur_)].end_ns;
    close(end > r_.last_ns ? end : r_.last_ns, "unfinished");
  }
}

}  // namespace ftskill::capture
