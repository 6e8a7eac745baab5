// firmware/som/som_monitor.hpp — seed 003 on the board: the contact-state monitor. A monitor
// (core/monitor.hpp) beside any strategy that runs every filtered sample through a trained
// self-organizing map (som.hpp) and names its contact state from the winning unit's label, or
// says it does not know: the sample is farther than the map's mu from every unit (seed 003 §6.2).
// docs/som.md, "The monitor on the board", gives the decisions and their reasons.
//
// WHAT IT DOES, per filtered sample (every sample of the pipeline, 1 kHz: the map's cost allows
// it, and a sample is what the map was trained on; a measurement window would hide a short
// unknown contact), while it runs (a map is loaded and the robot has not switched it off):
//   - best match of the sample's normalised wrench (Percept::pattern, centred: the "fullscale"
//     scaling of `ftskill som`, with the board's normalisation full scales);
//   - in contact (|F| of the sample at or above MonitorSettings::contact_force_mN): a sample
//     farther than mu is an unknown sample, and learning from it is vetoed; after
//     unknown_samples of them in a row the state is unknown (flag, FT_STATUS bit 12), and with
//     stop_on_unknown the monitor asks for a stop once (Fault::kMonitorUnknownState: FT_STOP
//     reason 9 "monitor", FT_FAULT 18); one known sample ends the unknown state;
//   - out of contact nothing is judged (the map knows contacts; free space is nobody's state);
//   - the regions' timing windows (seed 003 §5.2, som_timing.hpp), when the map carries them: a
//     contact begins at its first contact sample and ends after contact_end_ms without one; in
//     it, a region active outside its window or a required region skipped raises a timing alarm
//     (FT_MONITOR flag 0x04, latched until the contact ends; reported, it never stops motion);
//   - a report every report_every samples, and at once when an unknown state or an alarm begins.
//
// THE MAP IMAGE (som_image.hpp, record kind 4): check_map_image() says, changing nothing, whether
// an image fits this board: the image's own checks (decode_image's), six inputs (the board feeds
// the six F/T axes, no extra input), the "fullscale" scaling with the board's normalisation
// full scales (each input's centre 0, its full scale equal to the board's axis, in thousandths).
// load_map_image() then takes it (after that check; all or nothing).
//
// CAPACITY: BoardMap, FTSKILL_SOM_MAX_WIDTH x _HEIGHT x _INPUTS (firmware/som/CMakeLists.txt:
// 32 x 32 x 8 on the board and the host, 22 x 15 x 6, the seed's map, in the QEMU images, whose
// RAM budget is tighter). Memory: the map (17,528 B at 32 x 32 x 8; 4,416 B at 22 x 15 x 6), the
// report queue and counters (about 100 B).
// COST per sample: one best_match() (4,190 QEMU instructions at 22 x 15 x 6, 14,610 at 32 x 32 x 8;
// docs/som.md), one integer square root for the report's distance (about 400), O(1) else.
// Not thread-safe: the application's control task only.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/monitor.hpp"
#include "core/ring.hpp"
#include "som/som.hpp"
#include "som/som_image.hpp"
#include "som/som_timing.hpp"

#ifndef FTSKILL_SOM_MAX_WIDTH
#define FTSKILL_SOM_MAX_WIDTH 32
#endif
#ifndef FTSKILL_SOM_MAX_HEIGHT
#define FTSKILL_SOM_MAX_HEIGHT 32
#endif
#ifndef FTSKILL_SOM_MAX_INPUTS
#define FTSKILL_SOM_MAX_INPUTS 8
#endif

namespace ftskill::som {

using BoardMap = SelfOrganizingMap<FTSKILL_SOM_MAX_WIDTH, FTSKILL_SOM_MAX_HEIGHT, FTSKILL_SOM_MAX_INPUTS>;

// The FT_MONITOR flags (the same bits, proto::kMonitorFlag*; application.cpp asserts it).
constexpr std::uint8_t kFlagUnknownSample = 0x01;
constexpr std::uint8_t kFlagUnknownState = 0x02;
constexpr std::uint8_t kFlagTimingAlarm = 0x04;
constexpr std::uint8_t kFlagInContact = 0x08;
constexpr std::uint8_t kFlagStopAsked = 0x10;

struct MonitorSettings {
  bool stop_on_unknown = false;        // the reaction: false reports only; true stops motion
  std::uint16_t unknown_samples = 20;  // unknown samples in a row that make an unknown state (20 ms)
  std::uint16_t report_every = 10;     // a report every this many samples (100 Hz at 1 kHz); >= 1
  std::int32_t contact_force_mN = 1000;  // |F| from which a sample is a contact (1 N)
  std::uint16_t contact_end_ms = 100;    // a contact ends after this long without a contact sample
};

// Why a map image does not fit the board (check_map_image).
enum class MapFit : std::uint8_t {
  kFits = 0,
  kImage,      // the image's own checks refused it (`image` says which)
  kInputs,     // not the six F/T inputs
  kScaling,    // not the "fullscale" scaling
  kFullScaleMismatch,  // an input's centre is not 0 or its full scale is not the board's (`axis` says which)
};
struct MapCheck {
  MapFit fit = MapFit::kFits;
  ImageRefusal image = ImageRefusal::kNone;
  std::uint8_t axis = 0;
  bool ok() const { return fit == MapFit::kFits; }
};

// A map that does not fit (kInputs, kScaling, kFullScaleMismatch) as the detail of an image
// transfer's refusal (configuration mismatch, docs/can-protocol.md): bits 28-31 the check (1
// inputs, 2 scaling, 3 full scale), bits 24-27 the axis, bits 0-23 the board's full scale of that
// axis in thousandths (mN, mN·m); and back. O(1).
struct MapMismatch {
  MapFit fit = MapFit::kFits;
  std::uint8_t axis = 0;
  std::uint32_t full_scale_milli = 0;
};
constexpr std::uint32_t refusal_detail(const MapMismatch& m) {
  return ((static_cast<std::uint32_t>(m.fit) - static_cast<std::uint32_t>(MapFit::kImage)) << 28) |
         (static_cast<std::uint32_t>(m.axis & 0xFu) << 24) | (m.full_scale_milli & 0xFFFFFFu);
}
constexpr MapMismatch map_mismatch_of_detail(std::uint32_t detail) {
  return MapMismatch{static_cast<MapFit>((detail >> 28) + static_cast<std::uint32_t>(MapFit::kImage)),
                     static_cast<std::uint8_t>((detail >> 24) & 0xFu), detail & 0xFFFFFFu};
}

struct MonitorCounters {
  std::uint32_t samples = 0;          // judged in contact
  std::uint32_t unknown_samples = 0;  // of them, farther than mu
  std::uint32_t unknown_states = 0;   // unknown states begun
  std::uint32_t stops = 0;            // stops asked for
  std::uint32_t reports = 0;
  std::uint32_t reports_dropped = 0;  // the queue was full
  std::uint32_t maps_loaded = 0;
  std::uint32_t timing_alarms = 0;    // samples that began a timing alarm (TimingWatch counts the kinds)
};

class ContactStateMonitor final : public Monitor {
 public:
  explicit ContactStateMonitor(const MonitorSettings& settings = {});
  ContactStateMonitor(const ContactStateMonitor&) = delete;
  ContactStateMonitor& operator=(const ContactStateMonitor&) = delete;

  // Whether bytes[0 .. n) is a map this board takes, with the board's normalisation full scales
  // (N for forces, N·m for moments, ft::Normalisation's). Changes nothing. O(n).
  MapCheck check_map_image(const std::uint8_t* bytes, std::size_t n, const float full_scale[6]) const;
  // Loads an image check_map_image() accepted (anything else: refused, the map unchanged). The
  // monitor runs from then on unless the robot switched it off. O(n).
  ImageRefusal load_map_image(const std::uint8_t* bytes, std::size_t n);
  bool has_map() const { return map_.units() > 0; }
  const BoardMap& map() const { return map_; }

  // The robot's ROBOT_COMMAND monitors: run or not, and the reaction to an unknown state.
  void set_enabled(bool on);
  void set_stop_on_unknown(bool on) { settings_.stop_on_unknown = on; }
  bool running() const { return enabled_ && has_map(); }
  bool unknown_state() const { return unknown_state_; }

  // Monitor (core/monitor.hpp).
  MonitorVerdict on_percept(const Percept& p) override;
  void on_step(const CompletedStep&) override {}
  bool take_report(MonitorReport& out) override { return reports_.pop(out); }
  // Line 0: som map=WxH|none running=0|1 samples=N unknown=N unknown_states=N stops=N reports=N
  //         timing_outside=N timing_skipped=N
  bool write_report_line(std::size_t line, TextWriter& w) const override;

  const MonitorCounters& counters() const { return counters_; }
  const TimingWatch& timing() const { return timing_; }
  const Match& last_match() const { return last_; }

 private:
  void report(const Match& m, std::uint8_t flags);

  MonitorSettings settings_;
  BoardMap map_;
  bool enabled_ = true;
  bool unknown_state_ = false;
  bool stop_asked_ = false;        // this unknown state asked for its stop already
  std::uint16_t unknown_run_ = 0;  // unknown samples in a row
  std::uint16_t since_report_ = 0;
  bool in_contact_ = false;              // a contact is being followed (TimingWatch)
  std::uint64_t contact_start_us_ = 0;   // its first contact sample
  std::uint64_t last_contact_us_ = 0;    // its latest
  TimingWatch timing_;
  Match last_{};
  Ring<MonitorReport, 4> reports_;
  MonitorCounters counters_{};
};

}  // namespace ftskill::som
