// ports/linux/capture/bus_traffic.cpp — see bus_traffic.hpp.
#include "capture/bus_traffic.hpp"

#include <cmath>

namespace ftskill::capture {

BusTraffic::BusTraffic(const Dbc& protocol, int node_id) : protocol_(protocol), node_id_(node_id) {}

void BusTraffic::add_dbc(const Dbc& dbc) {
  const std::size_t file = files_.size();
  files_.push_back(dbc.name);
  const auto shift = static_cast<std::uint32_t>(node_id_ - 1);
  for (const DbcMessage& m : dbc.messages) {
    BusClash clash;
    clash.id = m.id;
    clash.extended = m.extended;
    clash.dropped_file = dbc.name;
    clash.dropped_message = m.name;
    // The protocol's messages are where the analysis reads them: DBC id - 1 + node id.
    const DbcMessage* ours = m.id >= shift ? protocol_.find(m.id - shift, m.extended) : nullptr;
    const auto it = taken_.find(m.id | (m.extended ? 0x80000000u : 0u));
    const int earlier = it == taken_.end() ? -1 : static_cast<int>(it->second);
    if (ours != nullptr) {
      clash.kept_file = protocol_.name;
      clash.kept_message = ours->name;
    } else if (earlier >= 0) {
      clash.kept_file = files_[origin_[static_cast<std::size_t>(earlier)]];
      clash.kept_message = merged_.messages[static_cast<std::size_t>(earlier)].name;
    } else {
      taken_.emplace(m.id | (m.extended ? 0x80000000u : 0u), merged_.messages.size());
      merged_.messages.push_back(m);
      origin_.push_back(file);
      continue;
    }
    clashes_.push_back(std::move(clash));
  }
  merged_.build_index();
  tallies_.resize(merged_.messages.size());
  std::size_t most = 1;
  for (std::size_t i = 0; i < merged_.messages.size(); ++i) {
    tallies_[i].signals.resize(merged_.messages[i].signals.size());
    if (merged_.messages[i].signals.size() > most) most = merged_.messages[i].signals.size();
  }
  values_.assign(most, 0.0);
}

bool BusTraffic::on_foreign_frame(const CaptureFrame& f) {
  const int mi = merged_.index_of(f.id, f.extended);
  if (mi < 0) return false;
  ++frames_;
  const DbcMessage& m = merged_.messages[static_cast<std::size_t>(mi)];
  BusMessageTally& t = tallies_[static_cast<std::size_t>(mi)];
  if (t.frames == 0) t.first_ns = f.time_ns;
  ++t.frames;
  t.last_ns = f.time_ns;
  if (f.kind == FrameKind::kRemote) {
    ++t.remote;
    return true;
  }
  if (f.len != m.length) {
    ++t.wrong_length;
    return true;
  }
  for (std::size_t i = 0; i < m.signals.size(); ++i) {
    const DbcSignal& s = m.signals[i];
    if (!m.present(i, f.data, f.len)) {
      values_[i] = std::nan("");
      continue;
    }
    const std::int64_t raw = s.raw(f.data, f.len);
    const double v = s.physical(raw);
    values_[i] = v;
    SignalTally& st = t.signals[i];
    if (st.count == 0 || v < st.min) st.min = v;
    if (st.count == 0 || v > st.max) st.max = v;
    ++st.count;
    st.sum += v;
    st.last = v;
    st.last_raw = raw;
  }
  if (observer_ != nullptr) observer_->on_message(mi, f, values_.data());
  return true;
}

}  // namespace ftskill::capture
