// ports/linux/capture/bus_traffic.hpp — the rest of the cell's bus: frames of the other nodes
// (robot controller, drives, grippers, I/O) decoded through the cell's own DBC files, beside the
// protocol's reconstruction (`ftskill capture --bus-dbc FILE`, host-only).
//
//   BusTraffic bus(protocol_dbc, node_id);
//   bus.add_dbc(parse_dbc_file("robot.dbc"));    // in the order given on the command line
//   SessionAnalysis a(protocol_dbc, options, observer, &bus);   // hands over what it does not know
//   ... a.add(frame) ...
//   bus.tallies()[i]                              // per message of bus.messages()
//
// Which file decodes an identifier: the protocol's DBC first (its ids shifted to the node, as the
// analysis reads them), then the bus files in the order added. When a later file defines an id
// already taken, the first definition wins and the clash is listed in clashes() (the later
// message is left out whole).
// Per message: frames, first and last time, frames with another length than the DBC's (not
// decoded), remote frames; per signal of the frames that carry it (multiplexing honoured): count,
// min, max, mean and the last value with its raw value (for its VAL_ text).
// Memory: the merged messages and one tally per message and signal, fixed after add_dbc.
// Cost: one hash lookup a frame, O(signals) to decode it; no allocation in the steady state.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "capture/capture_frame.hpp"
#include "capture/dbc.hpp"
#include "capture/session_analysis.hpp"

namespace ftskill::capture {

struct BusClash {
  std::uint32_t id = 0;
  bool extended = false;
  std::string kept_file, kept_message, dropped_file, dropped_message;
};

struct SignalTally {
  std::uint64_t count = 0;
  double min = 0.0, max = 0.0, sum = 0.0, last = 0.0;
  std::int64_t last_raw = 0;
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
};

struct BusMessageTally {
  std::uint64_t frames = 0, wrong_length = 0, remote = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  std::vector<SignalTally> signals;  // in the DBC's signal order
};

class BusTraffic final : public ForeignFrameSink {
 public:
  BusTraffic(const Dbc& protocol, int node_id);
  // Adds a bus DBC after the ones before (its name is dbc.name). Only before the first frame.
  void add_dbc(const Dbc& dbc);
  // Receives every decoded frame of a bus message (values in DBC signal order, NaN for a signal
  // the frame does not carry): the per-message CSV files.
  void set_observer(AnalysisObserver* observer) { observer_ = observer; }

  bool on_foreign_frame(const CaptureFrame& f) override;

  // The bus messages of every file, in file order (the clashes left out).
  const Dbc& messages() const { return merged_; }
  // The file (index into files()) that defines message i.
  std::size_t file_of(std::size_t message) const { return origin_[message]; }
  const std::vector<std::string>& files() const { return files_; }
  const std::vector<BusClash>& clashes() const { return clashes_; }
  const std::vector<BusMessageTally>& tallies() const { return tallies_; }
  std::uint64_t frames() const { return frames_; }

 private:
  const Dbc& protocol_;
  int node_id_;
  Dbc merged_;
  std::vector<std::size_t> origin_;
  std::unordered_map<std::uint32_t, std::size_t> taken_;  // id | 0x80000000 when extended -> message
  std::vector<std::string> files_;
  std::vector<BusClash> clashes_;
  std::vector<BusMessageTally> tallies_;
  std::vector<double> values_;
  AnalysisObserver* observer_ = nullptr;
  std::uint64_t frames_ = 0;
};

}  // namespace ftskill::capture
