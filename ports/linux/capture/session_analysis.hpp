// ports/linux/capture/session_analysis.hpp — what happened on the bus: frame counts per DBC
// message, E2E and bus errors, heartbeat gaps, and the insertions the board ran (host-only).
//
//   SessionAnalysis a(dbc, options);
//   while (capture.next(frame)) a.add(frame);
//   a.finish();                       // closes an insertion still open at the end of the capture
//   const AnalysisResult& r = a.result();
//
// Everything is decided from the frames as docs/can-protocol.md defines them, through the DBC's
// message and signal names (so the same code reads a DBC with other ids or node numbers):
// - E2E: every DBC message with signals `Crc` and `Counter` is checked as AUTOSAR profile 1 lays
//   it out (docs/can-protocol.md "E2E protection"): byte 0 = CRC-8 J1850 init 0, no final XOR,
//   over Data ID low, Data ID high (Data ID = the frame's id) and bytes 1..len-1; counter in the
//   low nibble of byte 1, 0..14, wrapping. As an observer of the bus (not a receiver), a counter
//   step of 0 is a repeat, a step above 1 is a gap (step-1 frames lost), 15 is invalid.
//   Frames failing the CRC or repeating a counter are refused by their receiver; the
//   reconstruction ignores them too.
// - Insertions: opened by ROBOT_COMMAND Command=insert (or acquire knowledge base, recorded as an
//   acquisition), or, when the capture starts in the middle, by the first FT_STATUS with Mode
//   inserting or FT_MOTION; closed by FT_STOP (the outcome is its Reason), by FT_STATUS leaving
//   the mode, by a new command, or by the end of the capture ("unfinished").
// - Board counts: FT_PROGRESS (when the DBC and the capture have it) gives the board's motions,
//   alignment motions, patterns learned and Z- motions of the insertion. A frame belongs to the
//   open insertion, or, when none is open, to the last one closed (the board keeps the counts
//   after the end and sends them once more right behind FT_STOP); acquisitions ignore it (the
//   counts are of the last insertion). The last such frame wins.
// - Forces: total force and total torque are seed 000 Eqs. (3) and (4) of each telemetry frame;
//   the merit figure is Eq. (2), F = sqrt(|f|^2 + S |m|^2) with S = 100 for N·m (docs/conventions.md, "Merit figure"),
//   from the force and torque frames of the same Sample.
// - Latencies: "wrench -> correction" for each FT_MOTION with a new Sequence, the time since the
//   latest wrench telemetry frame (what the board reacted to); "every wrench -> next correction"
//   the same measured from every telemetry frame in between (count, mean, min, max); "correction
//   -> ack" from the latest transmission of a Sequence to the ROBOT_MOTION_ACK carrying it.
// Memory: constant in the number of frames; per insertion a fixed-size record of about 9 KB (mostly
// its two latency histograms); lists of events keep their first `kKeptEvents` entries and count
// the rest. Cost: O(signals of the message) a
// frame, no allocation in the steady state.
#pragma once

#include <array>
#include <initializer_list>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "capture/capture_frame.hpp"
#include "capture/dbc.hpp"

namespace ftskill::capture {

struct AnalysisOptions {
  int node_id = 1;                         // ids = DBC id - 1 + node_id (the DBC lists node 1)
  double robot_heartbeat_timeout_s = 0.1;  // docs/can-protocol.md default
  double board_heartbeat_timeout_s = 0.0;  // 0: twice FT_HEARTBEAT's GenMsgCycleTime (else 0.2 s)
  double torque_scale = 100.0;             // S of the merit figure, N·m units
  bool decode_every_signal = false;        // for observers that want every signal (CSV)
};

// count, mean, min, max of a stream of values.
struct RunningStats {
  std::uint64_t count = 0;
  double sum = 0.0, min = 0.0, max = 0.0;
  void add(double v) {
    if (count == 0 || v < min) min = v;
    if (count == 0 || v > max) max = v;
    ++count;
    sum += v;
  }
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
};

// Latencies in a fixed log-spaced histogram (1 us .. 100 s, ~2% buckets) for percentiles.
struct LatencyStats {
  static constexpr int kBuckets = 960;
  RunningStats stats;  // seconds
  std::array<std::uint32_t, kBuckets> buckets{};
  void add(double seconds);
  double percentile(double p) const;  // seconds; 0 when empty
};

struct EventRecord {
  std::int64_t time_ns = 0;
  std::string kind;
  std::string message;
  std::uint16_t source = 0;
  std::uint64_t record = 0;
};

// An FT_FAULT as a capture shows it (the board's own crash record is ports/stm32f405's).
struct CapturedFault {
  std::int64_t time_ns = 0;
  unsigned code = 0;
  std::string name;
  unsigned emcy = 0;
  std::uint64_t data = 0;
};

struct Insertion {
  int number = 0;               // 1-based, in order of start
  std::string kind;             // "insert" or "acquire"
  std::int64_t start_ns = 0, end_ns = 0;
  bool started_by_command = false;  // false: the capture starts in the middle of it
  std::string start_reason;     // "command", "status", "motion"
  std::string outcome = "unfinished";
  int stop_reason = -1;         // FT_STOP Reason, -1 when it did not end with FT_STOP
  int option = -1;              // ROBOT_COMMAND Option (chamfer mode) when started by command
  double target_depth_um = 0.0;
  std::array<std::uint64_t, 12> motions_by_primitive{};
  std::array<std::uint64_t, 4> motions_by_phase{};  // alignment, insertion, exploration, recovery
  std::uint64_t motions = 0, retries = 0, acks_done = 0, acks_failed = 0, unacknowledged = 0;
  bool have_kb = false;
  unsigned pkb_first = 0, pkb_last = 0, ekb_first = 0, ekb_last = 0;
  std::array<std::uint64_t, 4> zone_entries{};
  std::array<double, 4> zone_time_s{};
  std::vector<int> zone_sequence;  // zones in the order entered (first kKeptEvents)
  double progress_max = 0.0;
  unsigned fault_bits = 0;         // OR of FT_STATUS FaultBits seen
  std::vector<CapturedFault> faults;
  RunningStats force, torque, merit;  // N, N·m, merit figure
  LatencyStats wrench_to_correction, correction_to_ack;
  RunningStats every_wrench_to_correction;
  double x_um = 0.0, y_um = 0.0, z_um = 0.0, rz_mdeg = 0.0;  // path rebuilt from the corrections

  // FT_MONITOR of the contact-state map (monitor 0) during the insertion: its reports, those in
  // contact, unknown samples, unknown states begun, and the winner trace of the contact reports
  // (unit column, row, label; consecutive repeats once, the first kKeptEvents).
  std::uint64_t monitor_reports = 0, monitor_in_contact = 0, monitor_unknown = 0, monitor_unknown_states = 0;
  bool monitor_unknown_state = false;
  std::vector<std::array<int, 3>> monitor_trace;

  // FT_PROGRESS, the board's own counts of this insertion (the last frame that belongs to it).
  bool have_progress = false;
  unsigned board_motions = 0, board_alignment = 0, board_learned = 0, board_z_minus = 0;

  // Patterns learned: FT_PROGRESS PatternsLearned when the capture has it, else the growth of
  // FT_STATUS EkbCount (older captures; the count of ARTMAP categories, which stays put when
  // learning only refines existing categories).
  std::int64_t patterns_learned() const {
    return have_progress ? static_cast<std::int64_t>(board_learned) : static_cast<std::int64_t>(ekb_last) - ekb_first;
  }
  // Alignment motions: FT_PROGRESS AlignmentMotions when present, else FT_MOTION frames of phase
  // alignment with a new Sequence.
  std::uint64_t alignment_motions() const { return have_progress ? board_alignment : motions_by_phase[0]; }
  bool failed() const;
};

struct MessageTally {
  std::uint64_t frames = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  std::uint64_t wrong_length = 0, remote = 0;
};

struct E2eTally {
  std::uint64_t checked = 0, crc_failures = 0, counter_gaps = 0, frames_lost = 0, repeats = 0, invalid_counter = 0;
};

// What the board's last FT_HEARTBEAT announced (protocol version 2; a 4-byte heartbeat is version 1
// and announces nothing more).
struct BoardAnnouncement {
  int protocol_version = 0;   // 0: no FT_HEARTBEAT seen
  std::string strategy;       // the DBC's name of the active strategy ("" for version 1)
  int monitors = 0;           // bit mask
  std::string configuration;  // "development defaults", "configured" ("" for version 1)
  std::uint64_t strategy_changes = 0;  // heartbeats that announced another strategy than the one before
};

struct AnalysisResult {
  std::uint64_t frames = 0, data_frames = 0, remote_frames = 0, error_frames = 0, fd_frames = 0;
  BoardAnnouncement board;
  std::int64_t first_ns = 0, last_ns = 0;
  std::vector<MessageTally> by_message;   // index = DBC message index
  std::vector<E2eTally> e2e;              // index = DBC message index (zero for unprotected ones)
  std::uint64_t unknown_frames = 0;  // in none of the DBC files (the protocol's and the bus's)
  std::map<std::uint32_t, std::uint64_t> unknown_ids;  // id (| 0x80000000 when extended), first 256 ids
  std::uint64_t unknown_ids_overflow = 0;
  std::map<std::string, std::uint64_t> bus_errors;   // error class name -> frames
  std::uint64_t heartbeat_gaps = 0;
  std::uint64_t events_total = 0;                    // everything in `events`, kept or not
  std::vector<EventRecord> events;                   // errors in time order (first kKeptEvents)
  std::vector<CapturedFault> faults;                 // every FT_FAULT (first kKeptEvents)
  std::uint64_t faults_total = 0;
  std::vector<Insertion> insertions;                 // kind insert and acquire
  std::vector<std::string> notes;                    // e.g. DBC lacks a message the reconstruction needs

  std::uint64_t error_count() const;  // E2E + wrong length + bus errors + heartbeat gaps
};

// Receives what the analysis sees, for CSV files and plots (all optional).
class AnalysisObserver {
 public:
  virtual ~AnalysisObserver() = default;
  // Every decoded frame of a DBC message (values in DBC signal order; only with decode_every_signal).
  virtual void on_message(int /*message*/, const CaptureFrame& /*f*/, const double* /*values*/) {}
  // A wrench sample (force and torque of the same Sample), totals by Eqs. (3), (4), merit Eq. (2).
  virtual void on_wrench(std::int64_t /*t*/, const double* /*f3*/, const double* /*m3*/, double /*total_force*/,
                         double /*total_torque*/, double /*merit*/) {}
  virtual void on_zone(std::int64_t /*t*/, int /*zone*/) {}
  // A new correction in insertion `number`, with the position after it.
  virtual void on_motion(int /*number*/, std::int64_t /*t*/, int /*primitive*/, int /*phase*/, double /*x_um*/,
                         double /*y_um*/) {}
};

// Takes the data and remote frames whose id the protocol's DBC does not have (the cell's other
// nodes: capture/bus_traffic.hpp).
class ForeignFrameSink {
 public:
  // True when the sink knows the frame's id: it is then not counted among the unknown ids.
  virtual bool on_foreign_frame(const CaptureFrame& f) = 0;

 protected:
  ~ForeignFrameSink() = default;
};

class SessionAnalysis {
 public:
  static constexpr std::size_t kKeptEvents = 1000;
  SessionAnalysis(const Dbc& dbc, const AnalysisOptions& options, AnalysisObserver* observer = nullptr,
                  ForeignFrameSink* foreign = nullptr);
  void add(const CaptureFrame& f);
  void finish();
  const AnalysisResult& result() const { return r_; }
  const Dbc& dbc() const { return dbc_; }

 private:
  struct Role {  // a DBC message and the indices of the signals the reconstruction reads
    int msg = -1;
    std::array<int, 6> sig{{-1, -1, -1, -1, -1, -1}};
  };
  Role announced_;  // FT_HEARTBEAT's version-2 signals, when the DBC has them
  struct Heartbeat {
    int msg = -1;
    double timeout_s = 0.0;
    bool seen = false;
    std::int64_t last_ns = 0;
  };
  struct E2eState {
    bool protect = false, seen = false;
    std::uint8_t last = 0;
  };

  Role role(const char* message, std::initializer_list<const char*> signal_names);
  double value(const Role& r, int k, const CaptureFrame& f) const;
  void event(std::int64_t t, const char* kind, std::string message, const CaptureFrame& f);
  bool check_e2e(int msg, const CaptureFrame& f);
  void bus_error(const CaptureFrame& f);
  void heartbeat(Heartbeat& hb, const CaptureFrame& f);
  void on_board_heartbeat(const CaptureFrame& f);
  Insertion& open(const char* kind, std::int64_t t, const char* reason);
  void close(std::int64_t t, const std::string& outcome);
  void on_command(const CaptureFrame& f);
  void on_motion(const CaptureFrame& f);
  void on_ack(const CaptureFrame& f);
  void on_stop(const CaptureFrame& f);
  void on_status(const CaptureFrame& f);
  void on_progress(const CaptureFrame& f);
  void on_monitor(const CaptureFrame& f);
  void on_wrench(const CaptureFrame& f, bool force);
  void on_fault(const CaptureFrame& f);
  std::string value_name(const Role& r, int k, double v) const;

  const Dbc& dbc_;
  AnalysisOptions opt_;
  AnalysisObserver* obs_;
  ForeignFrameSink* foreign_;
  AnalysisResult r_;
  std::vector<std::int16_t> std_index_;  // standard id -> message index, -1
  std::vector<E2eState> e2e_state_;
  std::vector<int> version_one_length_;  // per message: its VersionOneLength attribute, 0 when none
  std::vector<double> values_;
  Role command_, motion_, ack_, stop_, status_, progress_, force_, torque_, fault_, monitor_;
  Heartbeat robot_hb_, board_hb_;
  int cur_ = -1;  // index of the open insertion in r_.insertions
  int last_closed_ = -1;  // index of the insertion closed last (FT_PROGRESS after its end)
  bool cur_saw_active_ = false;  // the open insertion has seen its mode in FT_STATUS
  bool status_latched_ = false;  // after a close: FT_STATUS must leave the active mode first
  int last_mode_ = -1, last_zone_ = -1;
  std::int64_t last_status_ns_ = 0;
  // telemetry
  bool have_wrench_ = false;
  std::int64_t last_wrench_ns_ = 0;
  std::uint64_t pending_wrench_ = 0;
  double pending_wrench_sum_s_ = 0.0;
  std::int64_t pending_first_ns_ = 0;
  int force_sample_ = -1, torque_sample_ = -2;
  double f_[3] = {}, m_[3] = {};
  // motions awaiting acknowledgement: sequence -> latest transmission
  std::map<unsigned, std::int64_t> outstanding_;
  int last_sequence_ = -1;
};

}  // namespace ftskill::capture
