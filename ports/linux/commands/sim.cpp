// `ftskill sim`: the seed's peg-in-hole experiments in the simulated cell, with the firmware core
// (firmware/app Application, the board's code) in the loop over CAN frames and raw gauge samples.
//
//   ftskill sim [--peg square|circle|radiused-square] [--chamfer MM|none] [--clearance MM]
//               [--friction MU] [--kb acq|gvn|FILE] [--learning on|off]
//               [--offsets FILE.csv | --monte-carlo N --seed S --max-offset DX,DY,DRZ]
//               [--noise N,NM] [--full-scale N,NM[,MZ]] [--capture FILE.log|FILE.pcap] [--plots DIR] [--json FILE]
//               [--trace FILE.csv] [--quiet] [--collision MM] [--record FILE]
//               [--target builtin|host|qemu[:IMAGE]]
//
// Offsets default to the seed's: Table I/II (16, square and radiused-square) or Table III (10,
// circle). `--kb acq` first acquires the ACQ-PKB from scratch in the same scene; `--kb gvn` uses
// the given PKB the board boots with; `--kb FILE` pushes that base onto the board over CAN (the
// image transfer, kind 1) while it tares (read_kb_file below: an FTKB image, `ftskill kb export --format json`, or this command's
// own `--json` of a `--kb acq` run), so e.g. the square's ACQ-PKB can run the radiused-square. stdout: one table row per insertion and a summary; stderr: a
// progress line per insertion (unless --quiet). Exit 0 when every insertion succeeded, 1 when one
// failed, 2 bad command line, 3 bad input file (or board image), 4 unwritable output.
//
// --target: the board in the loop. builtin (default): the firmware core in this process, called
// directly; host: the same core behind the lockstep link (drivers/lockstep) in this process; qemu
// or qemu:IMAGE: the QEMU lockstep image (ftskill-netduinoplus2-lockstep.elf; default: $FTSKILL_QEMU_IMAGE,
// else build/qemu/bin/ beside this program's build/host/bin/). --record FILE writes the board's
// session (what it took in, tick by tick, and what it sent) for `ftskill replay-session`.
// --collision MM: after the insertions, one collision run (the peg 10 mm off the hole, on the
// part's top face, jogged MM into it in the board's first move); it succeeds when the board stops
// with "overload" (the force-limit stop). Reported as the last row, "collision" in the JSON.
//
// JSON (a contract; extend, never rename):
//   {"scene": {...}, "kb": "gvn", "learning": true, "acquisition": {...} (with --kb acq),
//    "boot": {"given_pkb", "provisioned", "kb_entries", "pretrained_pairs"} (built-in board),
//    "insertions": [{"offset": [dx, dy, drz], "success", "new_patterns", "alignment_motions",
//                    "total_motions", "peak_force_n", "peak_torque_nm", "sim_time_s",
//                    "stop", "final_xy_error_mm", "final_rz_deg"}],
//    "summary": {"insertions", "successes", "success_rate", "mean_alignment_motions",
//                "total_new_patterns", "mean_total_motions", "max_peak_force_n",
//                "max_peak_torque_nm"},
//    "collision": {... as an insertion} (with --collision),
//    "performance": {"wall_s", "insertions_per_s", "physics_share", "firmware_share",
//                    "board", "lockstep_ticks", "lockstep_ticks_per_s" (lockstep targets)}}
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "host/exit_code.hpp"
#include "kb_json/kb_json.hpp"
#include "kb/kb.hpp"
#include "persist/record_store.hpp"
#include "sim/descent.hpp"
#include "sim/experiment.hpp"
#include "som/som_image.hpp"

namespace {

using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitIoError;
using ftskill::host::kExitUsage;
using ftskill::sim::Offset;

struct SimOptions {
  std::string peg = "square";
  std::string chamfer = "5";
  double clearance_mm = 0.1;
  double friction = 0.3;
  bool compliant_tilt = false;  // the wrist's rx, ry hinges (SceneParams::compliant_tilt)
  double lateral_stiffness_n_per_mm = 0.0;  // SceneParams::k_lateral_n_per_m / 1000; 0: the arm's
  std::string kb = "gvn";
  std::string learning = "on";
  std::string offsets_path;
  int monte_carlo = 0;
  std::uint64_t seed = 1;
  std::string max_offset = "1.5,1.5,1.5";
  std::string noise = "0.02,0.002";
  // The built-in scene's contact forces at the acquisition's first touch are 1-3 N and 0.02-0.06
  // N·m; the firmware's default full scale (40 N, 2 N·m, the safety limits) flattens every pattern
  // to 0.5 +- 0.03 (docs/experiments.md). Per axis (seed 000 §4.2.2: normalised to the maximum
  // contact each component experiences): a chamfer contact's lever moments Mx, My reach w/2 * Fz
  // (0.1-0.2 N·m), while the rounded corner's stray Mx, My are 0.015-0.03 N·m and must read "med"
  // (0.4 N·m); the rotation jam at the entrance shows only 0.014-0.05 N·m of Mz, which must read
  // "pos"/"neg" (0.04 N·m; test_fuzzy.PerAxisFullScale). docs/ft-pipeline.md, "Normalisation".
  std::string full_scale = "2,0.4,0.04";
  std::string capture_path;
  std::string plots_dir;
  std::string json_path;
  std::string trace_path;
  bool quiet = false;
  std::string target = "builtin";
  std::string record_path;
  double collision_mm = 0.0;
  std::string descent_data;                 // FILE: seed 003's straight descents instead of insertions
  ftskill::sim::DescentSettings descent;    // --descent-rate, --descent-samples, --descent-speed, --descent-travel
  std::string monitor;                      // som:MAP (a board image of `ftskill som export`)
  std::string monitor_reaction = "report";  // report | stop
};

// Where the collision run starts: beside the hole, the peg's bottom over the part's flat top face
// (hole edge at 12.55 mm, chamfer to 17.55 mm for the built-in square peg).
const ftskill::sim::Offset kCollisionOffset{10.0, 0.0, 0.0};

// seed 000 Table I / II (the same 16 offsets) and Table III (circle).
const Offset kTableOne[16] = {{0.7, 0.8, 0.8},   {-0.8, 1.1, -0.8}, {-0.7, -0.5, 0.8}, {0.8, -0.9, -0.8},
                              {0.7, 0.8, -0.8},  {-0.8, 1.1, 0.8},  {-0.7, -0.5, -0.8}, {0.8, -0.9, 0.8},
                              {0.7, 0.8, 0.8},   {-0.8, 1.1, -0.8}, {-0.7, -0.5, 0.8}, {0.8, -0.9, -0.8},
                              {0.7, 0.8, -0.8},  {-0.8, 1.1, 0.8},  {-0.7, -0.5, -0.8}, {0.8, -0.9, 0.8}};
const Offset kTableThreeCircle[10] = {{0.7, 0.8, 0},  {-0.8, 1.1, 0}, {0.8, -0.9, 0}, {0.8, -0.9, 0},
                                      {-0.8, 1.1, 0}, {0.8, -0.9, 0}, {1.4, 1.6, 0},  {1.6, -1.8, 0},
                                      {1.4, 1.6, 0},  {-1.4, -1, 0}};

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(d)) {
      throw CommandError(kExitUsage, what + ": '" + item + "' is not a number");
    }
    v.push_back(d);
  }
  if (v.size() != count) {
    throw CommandError(kExitUsage, what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" +
                                       text + "'");
  }
  return v;
}

std::vector<Offset> read_offsets(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CommandError(kExitBadInput, "--offsets: cannot read " + path);
  std::vector<Offset> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (n == 1 && line.find("dx") != std::string::npos) continue;  // header dx_mm,dy_mm,drz_deg
    std::stringstream ss(line);
    std::string cell;
    double v[3];
    int k = 0;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double d = std::strtod(cell.c_str(), &end);
      while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
      if (k >= 3 || cell.empty() || end == cell.c_str() || *end != '\0' || !std::isfinite(d)) {
        throw CommandError(kExitBadInput, path + ":" + std::to_string(n) + ": column " + std::to_string(k + 1) +
                                              ": expected dx_mm,dy_mm,drz_deg, got '" + line + "'");
      }
      v[k++] = d;
    }
    if (k != 3) {
      throw CommandError(kExitBadInput, path + ":" + std::to_string(n) + ": expected 3 columns dx_mm,dy_mm,drz_deg, got " +
                                            std::to_string(k));
    }
    // The part's top face reaches 15 mm beyond the chamfer: up to 10 mm the peg lands on the part.
    if (std::fabs(v[0]) > 10 || std::fabs(v[1]) > 10 || std::fabs(v[2]) > 10) {
      throw CommandError(kExitBadInput, path + ":" + std::to_string(n) +
                                            ": offset outside the cell's range (|dx|,|dy| <= 10 mm, |drz| <= 10 deg)");
    }
    out.push_back({v[0], v[1], v[2]});
  }
  if (out.empty()) throw CommandError(kExitBadInput, path + ": no offsets");
  return out;
}

// Uniform offsets from a seeded splitmix64 (the same N, seed and range give the same list).
std::vector<Offset> monte_carlo_offsets(int n, std::uint64_t seed, const std::vector<double>& max) {
  std::uint64_t state = seed * 0x9E3779B97F4A7C15ull + 0x1234567ull;
  auto uniform = [&state] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0)) * 2.0 - 1.0;
  };
  std::vector<Offset> out;
  for (int i = 0; i < n; ++i) {
    const double dx = uniform() * max[0], dy = uniform() * max[1], drz = uniform() * max[2];
    out.push_back({std::round(dx * 1000) / 1000, std::round(dy * 1000) / 1000, std::round(drz * 1000) / 1000});
  }
  return out;
}

// --kb FILE: the knowledge base to push onto the board (a provisioning image, firmware/nnc), as
// the binary image of firmware/kb (`ftskill kb import` writes it; magic FTKB), the JSON of
// `ftskill kb export --format json` ("entries", "kind", "source") or the JSON this command writes
// with `--kb acq --json` ("acquisition.entries", kind acquired, source from "acquisition.chamfered").
// A CSV base converts with `ftskill kb import FILE.csv -o FILE.kb`. Anything else: exit 3.
std::vector<std::uint8_t> read_kb_file(const std::string& path) {
  namespace kb = ftskill::kb;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(kExitBadInput, "--kb " + path + ": cannot read the file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto base = std::make_unique<kb::KnowledgeBase>();
  const std::string where = "--kb " + path + ": ";
  if (bytes.size() >= 4 && std::equal(bytes.begin(), bytes.begin() + 4, "FTKB")) {
    const kb::ImageError e = base->parse(bytes.data(), bytes.size());
    if (e != kb::ImageError::kOk) throw CommandError(kExitBadInput, where + "image refused: " + kb::to_string(e));
    return bytes;
  }
  nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw CommandError(kExitBadInput, where + "neither a knowledge-base image (FTKB) nor JSON; convert a CSV base with "
                                              "`ftskill kb import FILE.csv -o FILE.kb`");
  }
  const ftskill::host::KbDocument d = ftskill::host::read_kb_json(j, "--kb " + path);
  if (d.entries.empty()) {
    throw CommandError(kExitBadInput, where + "no knowledge base in it (\"entries\" of `ftskill kb export --format json`, or "
                                              "\"acquisition.entries\" of `ftskill sim --kb acq --json`)");
  }
  kb::Kind kind = kb::Kind::kAcquired;
  kb::Source source = kb::Source::kChamferedRules;
  const std::string k = d.kind.empty() ? "acquired" : d.kind, src = d.source.empty() ? "chamfered" : d.source;
  if (!kb::parse_kind(k.c_str(), kind)) throw CommandError(kExitBadInput, where + "kind '" + k + "' is not given, acquired or enhanced");
  if (!kb::parse_source(src.c_str(), source)) {
    throw CommandError(kExitBadInput, where + "source '" + src + "' is not chamfered, chamferless or hand");
  }
  const std::vector<kb::Entry>& list = d.entries;
  if (list.size() > kb::kCapacity || !ftskill::ok(base->assign(list.data(), list.size(), kind, source))) {
    throw CommandError(kExitBadInput, where + std::to_string(list.size()) + " entries: the board holds at most " +
                                          std::to_string(kb::kCapacity));
  }
  std::vector<std::uint8_t> image(base->image_size());
  const ftskill::Result<std::size_t> n = base->serialise(image.data(), image.size());
  if (!n.ok()) throw CommandError(ftskill::host::kExitFailure, where + "cannot serialise the base");
  return image;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw CommandError(kExitIoError, "cannot write " + path);
  out << text;
}

// PNG plots with gnuplot (pngcairo or png terminal): data files and a script in DIR.
void write_plots(const std::string& dir, const std::vector<ftskill::sim::InsertionOutcome>& runs,
                 const std::string& title) {
  ::mkdir(dir.c_str(), 0755);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw CommandError(kExitIoError, "--plots: cannot create " + dir);
  std::ostringstream per, path;
  per << "# insertion peak_force_n peak_torque_nm final_rz_deg final_xy_error_mm alignment_motions\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    per << i + 1 << ' ' << runs[i].peak_force_n << ' ' << runs[i].peak_torque_nm << ' ' << std::fabs(runs[i].final_rz_deg)
        << ' ' << runs[i].final_xy_error_mm << ' ' << runs[i].alignment_motions << '\n';
    path << "# insertion " << i + 1 << "\n" << runs[i].offset.dx_mm << ' ' << runs[i].offset.dy_mm << "\n";
    for (const auto& m : runs[i].trace) path << m.x_mm << ' ' << m.y_mm << '\n';
    path << "\n\n";
  }
  write_text(dir + "/insertions.dat", per.str());
  write_text(dir + "/xy_path.dat", path.str());
  std::ostringstream g;
  g << "set terminal pngcairo size 900,520 noenhanced\n"
    << "set grid\nset key off\nset style fill solid 0.6\nset boxwidth 0.7\n"
    << "set xlabel 'insertion'\nset xtics 1\n"
    << "set output '" << dir << "/total_force.png'\nset title '" << title
    << ": peak total force per insertion (seed 000 Fig. 10)'\nset ylabel 'N'\n"
    << "plot '" << dir << "/insertions.dat' using 1:2 with boxes\n"
    << "set output '" << dir << "/total_torque.png'\nset title '" << title
    << ": peak total torque per insertion (seed 000 Fig. 11)'\nset ylabel 'N m'\n"
    << "plot '" << dir << "/insertions.dat' using 1:3 with boxes\n"
    << "set output '" << dir << "/residual_angle.png'\nset title '" << title
    << ": residual angle at the end (seed 000 Fig. 12)'\nset ylabel 'deg'\n"
    << "plot '" << dir << "/insertions.dat' using 1:4 with linespoints pt 7\n"
    << "set output '" << dir << "/xy_error.png'\nset title '" << title
    << ": |x| + |y| at the end (seed 000 Fig. 13)'\nset ylabel 'mm'\n"
    << "plot '" << dir << "/insertions.dat' using 1:5 with linespoints pt 7\n"
    << "set output '" << dir << "/xy_path.png'\nset size ratio -1\nset xtics auto\nset title '" << title
    << ": XY path of the peg, start to end'\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\n"
    << "plot '" << dir << "/xy_path.dat' using 1:2:(column(-2) + 1) with linespoints pt 7 ps 0.4 lc variable\n";
  write_text(dir + "/plots.gp", g.str());
  const std::string cmd = "gnuplot '" + dir + "/plots.gp' 2>&1";
  if (std::system(cmd.c_str()) != 0) throw CommandError(kExitIoError, "--plots: gnuplot failed on " + dir + "/plots.gp");
}

// One row of the result table.
std::string table_row(const std::string& label, const ftskill::sim::InsertionOutcome& r) {
  char off[64], row[256];
  std::snprintf(off, sizeof off, "(%.2f, %.2f, %.2f)", r.offset.dx_mm, r.offset.dy_mm, r.offset.drz_deg);
  std::snprintf(row, sizeof row, "%4s  %-22s %-7s %8d %9d %7d %8.2f %9.3f %7.2f", label.c_str(), off,
                r.success ? "ok" : "FAILED", r.new_patterns, r.alignment_motions, r.total_motions, r.peak_force_n,
                r.peak_torque_nm, r.sim_time_s);
  return row;
}

// An insertion's JSON object (the contract's field names).
nlohmann::json outcome_json(const ftskill::sim::InsertionOutcome& r) {
  return {{"offset", {r.offset.dx_mm, r.offset.dy_mm, r.offset.drz_deg}},
          {"success", r.success},
          {"new_patterns", r.new_patterns},
          {"alignment_motions", r.alignment_motions},
          {"total_motions", r.total_motions},
          {"peak_force_n", r.peak_force_n},
          {"peak_torque_nm", r.peak_torque_nm},
          {"sim_time_s", r.sim_time_s},
          {"stop", r.stop},
          {"final_xy_error_mm", r.final_xy_error_mm},
          {"final_rz_deg", r.final_rz_deg}};
}

// --monitor: the contact-state monitor's reports of one insertion (FT_MONITOR off the bus).
nlohmann::json monitor_json(const ftskill::sim::InsertionOutcome::Monitor& m) {
  nlohmann::json trace = nlohmann::json::array();
  for (const auto& u : m.trace) trace.push_back({u[0], u[1], u[2]});
  return {{"reports", m.reports},       {"in_contact", m.in_contact}, {"unknown", m.unknown},
          {"unknown_states", m.unknown_states}, {"trace", trace}};
}

// --monitor som:MAP: the map's board image, checked as the board checks its own part (the rest,
// its full scales against the board's, is the board's answer to the transfer).
std::vector<std::uint8_t> read_map_file(const std::string& spec) {
  if (spec.rfind("som:", 0) != 0) throw CommandError(kExitUsage, "--monitor: expected som:MAP, got '" + spec + "'");
  const std::string path = spec.substr(4);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(kExitBadInput, "--monitor " + path + ": cannot read the file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ftskill::som::ImageHeader h;
  const ftskill::som::ImageRefusal r = ftskill::som::read_image_header(bytes.data(), bytes.size(), h);
  if (r != ftskill::som::ImageRefusal::kNone) {
    throw CommandError(kExitBadInput, "--monitor " + path + ": not a map image (" + ftskill::som::to_string(r) +
                                          "; `ftskill som export --board` writes one)");
  }
  return bytes;
}

// --descent-data FILE: one straight guarded descent an offset row (sim/descent.hpp), no board, no
// correction; the samples from first contact as `ftskill som` data, one run a row:
// fx,fy,fz,mx,my,mz,t_ms,run (N, N·m, tool frame; t_ms after the run's first contact sample; run =
// the row's number from 1).
int run_descents(const SimOptions& o, const ftskill::sim::ExperimentSettings& s, const std::vector<Offset>& offsets) {
  using namespace ftskill::sim;
  Cell cell(s.scene);
  DescentSettings d = o.descent;
  d.noise_n = s.noise_n;
  d.noise_nm = s.noise_nm;
  std::mt19937_64 rng(o.seed);
  std::ostringstream csv;
  csv << "fx,fy,fz,mx,my,mz,t_ms,run\n";
  int contacted = 0;
  std::size_t samples = 0;
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const Descent r = guarded_descent(cell, offsets[i], d, rng);
    contacted += r.contacted ? 1 : 0;
    samples += r.samples.size();
    for (const ftskill::Wrench& w : r.samples) {
      char line[200];
      std::snprintf(line, sizeof line, "%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.1f,%zu\n", w.fx, w.fy, w.fz, w.mx, w.my, w.mz,
                    static_cast<double>(w.timestamp_us) / 1000.0, i + 1);
      csv << line;
    }
  }
  write_text(o.descent_data, csv.str());
  std::printf("descent data: %zu runs, %d with contact, %zu samples (%d a run from first contact%s) -> %s\n",
              offsets.size(), contacted, samples, d.window_samples, d.contact_only ? ", contact samples only" : "",
              o.descent_data.c_str());
  return ftskill::host::kExitOk;
}

int run_sim(const SimOptions& o) {
  using namespace ftskill::sim;
  ExperimentSettings s;
  try {
    s.scene.peg = parse_peg_shape(o.peg);
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsage, std::string("--peg: ") + e.what());
  }
  if (o.chamfer == "none") {
    s.scene.chamfer_mm = 0.0;
  } else {
    s.scene.chamfer_mm = parse_numbers(o.chamfer, 1, "--chamfer (MM or none)")[0];
  }
  s.scene.clearance_mm = o.clearance_mm;
  s.scene.friction = o.friction;
  s.scene.compliant_tilt = o.compliant_tilt;
  s.scene.k_lateral_n_per_m = o.lateral_stiffness_n_per_mm * 1000.0;
  try {
    s.scene.validate();
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitUsage, std::string("scene: ") + e.what());
  }
  const std::vector<double> noise = parse_numbers(o.noise, 2, "--noise");
  if (noise[0] < 0 || noise[1] < 0) throw CommandError(kExitUsage, "--noise: must be >= 0");
  s.noise_n = noise[0];
  s.noise_nm = noise[1];
  // N,NM or N,NM,MZ: a third number is Mz's own full scale (per-axis normalisation).
  const std::size_t fs_count = std::count(o.full_scale.begin(), o.full_scale.end(), ',') == 2 ? 3 : 2;
  const std::vector<double> fs = parse_numbers(o.full_scale, fs_count, "--full-scale (N,NM or N,NM,MZ)");
  for (double v : fs) {
    if (v < 0) throw CommandError(kExitUsage, "--full-scale: must be >= 0 (0 = firmware default)");
  }
  s.full_scale_n = fs[0];
  s.full_scale_nm = fs[1];
  s.full_scale_mz_nm = fs_count == 3 ? fs[2] : 0.0;
  s.seed = o.seed;
  s.learning = o.learning == "on";
  s.board_target = o.target;
  s.record_path = o.record_path;
  const bool kb_file = o.kb != "acq" && o.kb != "gvn";
  if (kb_file) s.kb_image = read_kb_file(o.kb);
  if (!o.monitor.empty()) s.map_image = read_map_file(o.monitor);
  s.monitor_stop = o.monitor_reaction == "stop";

  std::vector<Offset> offsets;
  if (!o.offsets_path.empty()) {
    offsets = read_offsets(o.offsets_path);
  } else if (o.monte_carlo > 0) {
    const std::vector<double> max = parse_numbers(o.max_offset, 3, "--max-offset");
    if (max[0] < 0 || max[1] < 0 || max[2] < 0 || max[0] > 5 || max[1] > 5 || max[2] > 10) {
      throw CommandError(kExitUsage, "--max-offset: each component must be in [0, 5] mm, [0, 5] mm, [0, 10] deg");
    }
    offsets = monte_carlo_offsets(o.monte_carlo, o.seed, max);
  } else if (s.scene.peg == PegShape::kCircle) {
    offsets.assign(std::begin(kTableThreeCircle), std::end(kTableThreeCircle));
  } else {
    offsets.assign(std::begin(kTableOne), std::end(kTableOne));
  }

  // canio's writers, as `ftskill can` and `ftskill run` use them: FILE.pcap a pcap, any other name
  // a candump log (the simulation has always written a log for any other name).
  std::unique_ptr<ftskill::canio::CaptureWriter> capture;
  if (!o.capture_path.empty()) {
    try {
      const bool pcap = o.capture_path.size() >= 5 && o.capture_path.compare(o.capture_path.size() - 5, 5, ".pcap") == 0;
      if (pcap) {
        capture = std::make_unique<ftskill::canio::PcapWriter>(o.capture_path);
      } else {
        capture = std::make_unique<ftskill::canio::CandumpLogWriter>(o.capture_path, "can0");
      }
    } catch (const std::exception& e) {
      throw CommandError(kExitIoError, e.what());  // "--capture: cannot write PATH"
    }
  }
  if (!o.json_path.empty()) {  // fail early, before minutes of simulation
    std::ofstream probe(o.json_path);
    if (!probe) throw CommandError(kExitIoError, "--json: cannot write " + o.json_path);
  }

  if (!o.descent_data.empty()) return run_descents(o, s, offsets);
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<Experiment> experiment;
  try {
    experiment = std::make_unique<Experiment>(s, capture.get());
  } catch (const ImageRefused& e) {
    const bool map = e.kind == ftskill::persist::kKindContactStateMap;
    throw CommandError(kExitBadInput, (map ? "--monitor " + o.monitor : "--kb " + o.kb) + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    if (!kb_file) throw;
    throw CommandError(kExitBadInput, std::string("--kb ") + o.kb + ": " + e.what());
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind("cannot write", 0) == 0) throw CommandError(kExitIoError, "--record: " + what);
    if (o.target == "builtin") throw;
    throw CommandError(kExitBadInput, "--target " + o.target + ": " + what);
  }
  Experiment& ex = *experiment;
  nlohmann::json j;
  j["scene"] = {{"peg", to_string(s.scene.peg)},     {"peg_size_mm", s.scene.peg_size_mm},
                {"clearance_mm", s.scene.clearance_mm}, {"chamfer_mm", s.scene.chamfer_mm},
                {"friction", s.scene.friction},       {"hole_depth_mm", s.scene.hole_depth_mm},
                {"peg_length_mm", s.scene.peg_length_mm}, {"start_height_mm", s.scene.start_height_mm},
                {"three_quarter_depth_mm", s.scene.three_quarter_depth_mm()}};
  j["full_scale"] = {{"n", s.full_scale_n}, {"nm", s.full_scale_nm},
                     {"mz_nm", s.full_scale_mz_nm > 0 ? s.full_scale_mz_nm : s.full_scale_nm}};
  j["kb"] = o.kb;
  if (const ftskill::Application* board = ex.builtin_board()) {  // a lockstep board reports over CAN only
    j["boot"] = {{"given_pkb", board->nnc().boot_report().given_pkb},
                 {"provisioned", board->nnc().boot_report().provisioned},
                 {"kb_entries", board->nnc().knowledge_base().size()},
                 {"pretrained_pairs", board->nnc().boot_report().pretrained_pairs}};
  }
  j["learning"] = s.learning;
  j["seed"] = o.seed;
  std::printf("ftskill sim: %s peg, %s, clearance %.3f mm, friction %.2f, %s, learning %s, %zu insertions\n",
              to_string(s.scene.peg),
              s.scene.chamfer_mm > 0 ? ("chamfer " + std::to_string(s.scene.chamfer_mm).substr(0, 4) + " mm").c_str()
                                     : "chamferless",
              s.scene.clearance_mm, s.scene.friction, o.kb == "acq" ? "ACQ-PKB acquired here" : (kb_file ? ("KB " + o.kb).c_str() : "GVN-PKB"),
              o.learning.c_str(), offsets.size());
  std::vector<MotionSample> acquisition_trace;
  if (o.kb == "acq") {
    const AcquisitionOutcome a = ex.acquire_pkb();
    j["acquisition"] = {{"ok", a.ok},         {"message", a.message},     {"pkb_entries", a.pkb_entries},
                        {"motions", a.motions}, {"sim_time_s", a.sim_time_s}, {"chamfered", a.chamfered}};
    std::printf("ACQ-PKB: %s, %d entries, %d motions, %.1f s simulated, %s rules\n", a.ok ? "acquired" : "FAILED",
                a.pkb_entries, a.motions, a.sim_time_s, a.chamfered ? "chamfered" : "chamferless");
    acquisition_trace = a.trace;
    // The acquired base itself, for whoever tunes the skill: normalised pattern and motion.
    // (Only the built-in board's: a lockstep board tells its KB's size, not its entries.)
    // The same entries as `ftskill kb export --format json` writes (kb_json), none when it is empty.
    if (ex.builtin_board() != nullptr && ex.builtin_board()->nnc().knowledge_base().size() > 0) {
      j["acquisition"]["entries"] = ftskill::host::kb_entries_json(ex.builtin_board()->nnc().knowledge_base());
    }
    if (!a.ok) {
      std::fprintf(stderr, "ftskill sim: ACQ-PKB acquisition failed: %s\n", a.message.c_str());
    }
  }
  std::printf("%4s  %-22s %-7s %8s %9s %7s %8s %9s %7s\n", "#", "offset (mm, mm, deg)", "result", "new_pat",
              "alignment", "total", "peak_F_N", "peak_M_Nm", "time_s");
  std::vector<InsertionOutcome> runs;
  int successes = 0, new_patterns = 0;
  double sum_align = 0, sum_total = 0, max_f = 0, max_m = 0;
  bool collision_ok = true;
  nlohmann::json collision_json;
  const std::size_t rows = offsets.size() + (o.collision_mm > 0 ? 1 : 0);
  for (std::size_t i = 0; i < rows; ++i) {
    const bool collision = i == offsets.size();
    if (collision) {
      InsertionOutcome r = ex.collide(kCollisionOffset, o.collision_mm);
      r.success = collision_ok = r.stop == "overload";
      std::printf("%s  collision %.1f mm: stop %s\n", table_row("C", r).c_str(), o.collision_mm, r.stop.c_str());
      if (!o.quiet) std::fprintf(stderr, "sim: collision %s stop=%s\n", collision_ok ? "ok" : "FAILED", r.stop.c_str());
      collision_json = outcome_json(r);
      collision_json["press_mm"] = o.collision_mm;
      break;
    }
    InsertionOutcome r = ex.insert(offsets[i]);
    successes += r.success ? 1 : 0;
    new_patterns += r.new_patterns;
    sum_align += r.alignment_motions;
    sum_total += r.total_motions;
    max_f = std::fmax(max_f, r.peak_force_n);
    max_m = std::fmax(max_m, r.peak_torque_nm);
    char off[64];
    std::snprintf(off, sizeof off, "(%.2f, %.2f, %.2f)", r.offset.dx_mm, r.offset.dy_mm, r.offset.drz_deg);
    std::printf("%s\n", table_row(std::to_string(i + 1), r).c_str());
    if (!o.quiet) {
      std::fprintf(stderr, "sim: %zu/%zu %s %s stop=%s motions=%d success %d/%zu\n", i + 1, offsets.size(), off,
                   r.success ? "ok" : "FAILED", r.stop.c_str(), r.total_motions, successes, i + 1);
    }
    j["insertions"].push_back(outcome_json(r));
    if (!o.monitor.empty()) j["insertions"].back()["monitor"] = monitor_json(r.monitor);
    runs.push_back(std::move(r));
  }
  try {
    ex.finish();
  } catch (const std::runtime_error& e) {
    throw CommandError(kExitIoError, std::string("board session: ") + e.what());
  }
  if (!collision_json.is_null()) j["collision"] = collision_json;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double n = static_cast<double>(runs.size());
  const auto& share = ex.time_share();
  const double busy = share.physics_s + share.firmware_s;
  j["summary"] = {{"insertions", runs.size()},
                  {"successes", successes},
                  {"success_rate", successes / n},
                  {"mean_alignment_motions", sum_align / n},
                  {"total_new_patterns", new_patterns},
                  {"mean_total_motions", sum_total / n},
                  {"max_peak_force_n", max_f},
                  {"max_peak_torque_nm", max_m}};
  j["performance"] = {{"wall_s", wall},
                      {"insertions_per_s", n / wall},
                      {"physics_share", busy > 0 ? share.physics_s / busy : 0.0},
                      {"firmware_share", busy > 0 ? share.firmware_s / busy : 0.0}};
  j["performance"]["board"] = o.target;
  if (ex.lockstep() != nullptr) {
    const auto ticks = ex.lockstep()->counters().ticks;
    j["performance"]["lockstep_ticks"] = ticks;
    j["performance"]["lockstep_ticks_per_s"] = ticks / wall;
    std::printf("board: %s over the lockstep link, %llu ticks, %.0f ticks/s\n", o.target.c_str(),
                static_cast<unsigned long long>(ticks), ticks / wall);
  }
  std::printf("summary: success %d/%zu (%.1f %%), mean alignment motions %.1f, mean total motions %.1f, new patterns "
              "%d, max peak force %.2f N, max peak torque %.3f N m\n",
              successes, runs.size(), 100.0 * successes / n, sum_align / n, sum_total / n, new_patterns, max_f, max_m);
  if (!o.monitor.empty()) {
    int reports = 0, contact = 0, unknown = 0, states = 0, flagged = 0;
    for (const auto& r : runs) {
      reports += r.monitor.reports;
      contact += r.monitor.in_contact;
      unknown += r.monitor.unknown;
      states += r.monitor.unknown_states;
      if (2 * r.monitor.unknown > r.monitor.in_contact && r.monitor.in_contact > 0) ++flagged;  // docs/som.md
    }
    j["monitor"] = {{"reaction", o.monitor_reaction}, {"reports", reports}, {"in_contact", contact},
                    {"unknown", unknown}, {"unknown_states", states}, {"flagged_runs", flagged}};
    std::printf("monitor: %d reports, %d in contact, %d unknown (%.1f %% of those), %d unknown states, %d of %zu runs "
                "flagged unknown\n",
                reports, contact, unknown, contact > 0 ? 100.0 * unknown / contact : 0.0, states, flagged, runs.size());
  }
  std::printf("performance: %.2f s wall, %.2f insertions/s, physics %.0f %% / firmware core %.0f %% of the loop\n", wall,
              n / wall, busy > 0 ? 100.0 * share.physics_s / busy : 0.0, busy > 0 ? 100.0 * share.firmware_s / busy : 0.0);
  if (!o.json_path.empty()) write_text(o.json_path, j.dump(2) + "\n");
  if (!o.trace_path.empty()) {
    std::ostringstream t;
    t << "insertion,motion,primitive,x_mm,y_mm,rz_deg,depth_mm,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm\n";
    for (std::size_t i = 0; i <= runs.size(); ++i) {  // insertion 0: the ACQ-PKB acquisition
      const std::vector<MotionSample>& tr = i == 0 ? acquisition_trace : runs[i - 1].trace;
      for (std::size_t k = 0; k < tr.size(); ++k) {
        const MotionSample& m = tr[k];
        t << i << ',' << k + 1 << ',' << ftskill::to_string(m.primitive) << ',' << m.x_mm << ',' << m.y_mm << ','
          << m.rz_deg << ',' << m.depth_mm << ',' << m.wrench.fx << ',' << m.wrench.fy << ',' << m.wrench.fz << ','
          << m.wrench.mx << ',' << m.wrench.my << ',' << m.wrench.mz << '\n';
      }
    }
    write_text(o.trace_path, t.str());
    // rows of insertion 0 are the acquisition (with --kb acq)
  }
  if (!o.plots_dir.empty()) {
    std::string title = std::string(to_string(s.scene.peg)) + ", " + (o.kb == "acq" ? "ACQ-PKB" : (kb_file ? "KB " + o.kb : "GVN-PKB"));
    write_plots(o.plots_dir, runs, title);
  }
  return successes == static_cast<int>(runs.size()) && collision_ok ? ftskill::host::kExitOk
                                                                     : ftskill::host::kExitFailure;
}

}  // namespace

void register_sim(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run the seed's peg-in-hole experiments in the simulated cell");
  cmd->add_option("--peg", o->peg, "square, circle or radiused-square")
      ->check(CLI::IsMember({"square", "circle", "radiused-square"}))
      ->capture_default_str();
  cmd->add_option("--chamfer", o->chamfer, "45-degree chamfer width in mm, or none")->capture_default_str();
  cmd->add_option("--clearance", o->clearance_mm, "diametral clearance in mm")->capture_default_str();
  cmd->add_option("--friction", o->friction, "Coulomb friction coefficient")->capture_default_str();
  cmd->add_flag("--compliant-tilt", o->compliant_tilt, "a compliant wrist: the peg may tilt about x and y");
  cmd->add_option("--lateral-stiffness", o->lateral_stiffness_n_per_mm,
                  "N/mm: the wrist's x, y stiffness (a compliant wrist or fixture; 0: the arm's 50)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--descent-data", o->descent_data,
                  "FILE: a straight guarded descent an offset instead of insertions; the contact samples as "
                  "ftskill som data (seed 003)");
  cmd->add_option("--descent-rate", o->descent.rate_hz, "Hz: the descent's sample rate")
      ->check(CLI::Range(1.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--descent-samples", o->descent.window_samples, "samples a descent keeps from first contact")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--descent-speed", o->descent.speed_mm_s, "mm/s: the descent's speed")
      ->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  cmd->add_option("--descent-travel", o->descent.max_travel_mm, "mm: the descent's longest travel")
      ->check(CLI::Range(0.1, 100.0))
      ->capture_default_str();
  cmd->add_flag("--descent-contact-only", o->descent.contact_only,
                "keep only the window's samples of at least 1 N (what the board's monitor sees)");
  cmd->add_option("--monitor", o->monitor,
                  "som:MAP: push the contact-state map MAP (ftskill som export --board) and run the monitor");
  cmd->add_option("--monitor-reaction", o->monitor_reaction, "report (default) or stop on an unknown contact state")
      ->check(CLI::IsMember({"report", "stop"}))->capture_default_str();
  cmd->add_option("--kb", o->kb, "acq (acquire the ACQ-PKB here first), gvn (given PKB) or FILE")->capture_default_str();
  cmd->add_option("--learning", o->learning, "on-line learning on or off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  auto* offsets = cmd->add_option("--offsets", o->offsets_path, "CSV of offsets, rows dx_mm,dy_mm,drz_deg");
  auto* mc = cmd->add_option("--monte-carlo", o->monte_carlo, "N random offsets (uniform within --max-offset)")
                 ->check(CLI::Range(1, 100000));
  mc->excludes(offsets);
  offsets->excludes(mc);
  cmd->add_option("--seed", o->seed, "seed of the random offsets and the sensor noise")->capture_default_str();
  cmd->add_option("--max-offset", o->max_offset, "DX,DY,DRZ: half-ranges of the random offsets (mm, mm, deg)")
      ->capture_default_str();
  cmd->add_option("--noise", o->noise, "N,NM: sensor noise sigma on force and moment axes")->capture_default_str();
  cmd->add_option("--full-scale", o->full_scale,
                  "N,NM[,MZ]: normalisation full scale the board uses, forces, moments and optionally Mz alone "
                  "(0 = the firmware's default 40 N, 2 N m)")
      ->capture_default_str();
  cmd->add_option("--capture", o->capture_path, "write every CAN frame: FILE.log (candump) or FILE.pcap");
  cmd->add_option("--plots", o->plots_dir, "write PNG plots (gnuplot) into DIR");
  cmd->add_option("--json", o->json_path, "write the results as JSON to FILE");
  cmd->add_option("--trace", o->trace_path, "write every executed motion (pose, settled wrench) as CSV to FILE");
  cmd->add_flag("--quiet", o->quiet, "no progress lines on stderr");
  cmd->add_option("--target", o->target, "the board: builtin, host (lockstep link in process) or qemu[:IMAGE]")
      ->check([](const std::string& t) {
        if (t == "builtin" || t == "host" || t == "qemu" || (t.rfind("qemu:", 0) == 0 && t.size() > 5)) return std::string();
        return std::string("--target: builtin, host, qemu or qemu:IMAGE, not '") + t + "'";
      })
      ->capture_default_str();
  cmd->add_option("--record", o->record_path, "write the board's session (inputs per tick, frames sent) to FILE");
  cmd->add_option("--collision", o->collision_mm, "after the insertions, a collision run pressing MM into the part")
      ->check(CLI::Range(0.0, 20.0));
  cmd->callback([o]() { ftskill::host::run_command("sim", [&] { return run_sim(*o); }); });
}
