// firmware/som/som_monitor.cpp — see som_monitor.hpp.
#include "som/som_monitor.hpp"

namespace ftskill::som {

namespace {

// An input's full scale in thousandths (mN, mN·m) from the board's N or N·m, rounded.
std::uint32_t milli(float v) { return v > 0.0f ? static_cast<std::uint32_t>(v * 1000.0f + 0.5f) : 0; }

}  // namespace

ContactStateMonitor::ContactStateMonitor(const MonitorSettings& settings) : settings_(settings) {
  if (settings_.report_every == 0) settings_.report_every = 1;
  if (settings_.unknown_samples == 0) settings_.unknown_samples = 1;
}

MapCheck ContactStateMonitor::check_map_image(const std::uint8_t* bytes, std::size_t n, const float full_scale[6]) const {
  MapCheck c;
  ImageHeader h;
  c.image = check_image<FTSKILL_SOM_MAX_WIDTH, FTSKILL_SOM_MAX_HEIGHT, FTSKILL_SOM_MAX_INPUTS>(bytes, n, h);
  if (c.image != ImageRefusal::kNone) {
    c.fit = MapFit::kImage;
    return c;
  }
  if (h.shape.inputs != 6) {
    c.fit = MapFit::kInputs;
    return c;
  }
  if (h.description.scaling != Scaling::kFullScales) {
    c.fit = MapFit::kScaling;
    return c;
  }
  for (std::uint8_t k = 0; k < 6; ++k) {
    const InputScale& s = h.description.input[k];
    if (s.centre_milli != 0 || s.full_scale_milli != milli(full_scale[k])) {
      c.fit = MapFit::kFullScaleMismatch;
      c.axis = k;
      return c;
    }
  }
  return c;
}

ImageRefusal ContactStateMonitor::load_map_image(const std::uint8_t* bytes, std::size_t n) {
  ImageDescription description;
  const ImageRefusal r = decode_image(bytes, n, map_, description);
  if (r != ImageRefusal::kNone) return r;
  ++counters_.maps_loaded;
  timing_.set_windows(description.window, description.label_count);
  in_contact_ = false;
  unknown_state_ = false;
  stop_asked_ = false;
  unknown_run_ = 0;
  since_report_ = 0;
  return r;
}

void ContactStateMonitor::set_enabled(bool on) {
  enabled_ = on;
  if (!on) {
    unknown_state_ = false;
    unknown_run_ = 0;
  }
}

MonitorVerdict ContactStateMonitor::on_percept(const Percept& p) {
  MonitorVerdict v;
  if (!running() || !p.sensor_ok) return v;
  BoardMap::Input x{};
  for (int k = 0; k < 6; ++k) x[k] = centred(p.pattern.v[k]);
  const Match m = map_.best_match(x);
  if (!m.found()) return v;
  last_ = m;
  const std::int64_t fx = p.force_mN[0], fy = p.force_mN[1], fz = p.force_mN[2];
  const std::int64_t contact = settings_.contact_force_mN;
  const bool in_contact = fx * fx + fy * fy + fz * fz >= contact * contact;
  std::uint8_t flags = in_contact ? kFlagInContact : 0;
  const bool began = !unknown_state_;
  std::uint8_t timing_begun = 0;
  if (in_contact) {
    if (!in_contact_) {
      in_contact_ = true;
      contact_start_us_ = p.time_us;
      timing_.begin_contact();
    }
    last_contact_us_ = p.time_us;
    const std::uint64_t t_ms = p.time_us > contact_start_us_ ? (p.time_us - contact_start_us_) / 1000u : 0u;
    timing_begun = timing_.on_sample(t_ms > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(t_ms),
                                     m.unknown ? kUnlabelled : m.label);
  } else if (in_contact_ && p.time_us - last_contact_us_ > 1000u * settings_.contact_end_ms) {
    in_contact_ = false;
    timing_begun = timing_.end_contact();
  }
  if (timing_begun != 0) ++counters_.timing_alarms;
  if (timing_.alarmed() && (in_contact_ || timing_begun != 0)) flags |= kFlagTimingAlarm;
  if (in_contact) {
    ++counters_.samples;
    if (m.unknown) {
      ++counters_.unknown_samples;
      flags |= kFlagUnknownSample;
      v.veto_learning = true;
      if (unknown_run_ < settings_.unknown_samples) ++unknown_run_;
      if (unknown_run_ >= settings_.unknown_samples) unknown_state_ = true;
    } else {
      unknown_run_ = 0;
      unknown_state_ = false;
      stop_asked_ = false;
    }
  }
  if (unknown_state_) {
    flags |= kFlagUnknownState;
    if (began) ++counters_.unknown_states;
    if (settings_.stop_on_unknown && !stop_asked_) {
      stop_asked_ = true;
      ++counters_.stops;
      v.stop = Fault::kMonitorUnknownState;
      flags |= kFlagStopAsked;
    }
  }
  ++since_report_;
  if (since_report_ >= settings_.report_every || (unknown_state_ && began) || timing_begun != 0) {
    since_report_ = 0;
    report(m, flags);
  }
  return v;
}

void ContactStateMonitor::report(const Match& m, std::uint8_t flags) {
  MonitorReport r;
  r.unit = static_cast<std::uint16_t>(m.x | (m.y << 8));
  r.state = m.label;
  r.distance = isqrt_rounded(m.squared_distance);  // LSB: 1/16384 of a full scale
  r.flags = flags;
  if (reports_.push(r)) {
    ++counters_.reports;
  } else {
    ++counters_.reports_dropped;
  }
}

bool ContactStateMonitor::write_report_line(std::size_t line, TextWriter& w) const {
  if (line != 0) return false;
  w.str("som map=");
  if (has_map()) {
    w.u64(map_.shape().width).ch('x').u64(map_.shape().height);
  } else {
    w.str("none");
  }
  w.str(" running=").u64(running() ? 1 : 0).str(" samples=").u64(counters_.samples)
      .str(" unknown=").u64(counters_.unknown_samples).str(" unknown_states=").u64(counters_.unknown_states)
      .str(" stops=").u64(counters_.stops).str(" reports=").u64(counters_.reports)
      .str(" timing_outside=").u64(timing_.counters().outside).str(" timing_skipped=").u64(timing_.counters().skipped)
      .ch('\n');
  return true;
}

}  // namespace ftskill::som
