// `ftskill som`: the self-organizing map of seed 003 on the host: train, label, eval, classify,
// export, plot, and the planar peg's samples of seed 003 section 4 (planar-states). The map is the
// firmware's (firmware/som), trained with the board's integer update. A contract: keep names,
// options and JSON fields stable (docs/som.md, "ftskill som").
//
//   ftskill som train --data FILE... --size WxH [--topology rect|hexa] [--neighbourhood bubble|gaussian]
//                     [--init random|linear] [--init-map MAP] [--order STEPS,ALPHA,RADIUS]
//                     [--tune STEPS,ALPHA,RADIUS] [--seed N] [--scale none|fullscale|zscore]
//                     [--force-full-scale N] [--torque-full-scale NM] [--mz-full-scale NM] [--sample-rate HZ]
//                     [--window MS] --out MAP
//   ftskill som label --map MAP --data FILE... [--mu D | --mu-quantile Q --mu-margin M] [--out MAP]
//   ftskill som eval --map MAP --data FILE... [--json FILE]
//   ftskill som classify --map MAP --data FILE
//   ftskill som export --map MAP --board FILE
//   ftskill som plot --map MAP [--data FILE [--run RUN]] --out DIR
//   ftskill som planar-states --out FILE [--states LIST] [--samples N] [--seed N] [--no-angle]
//                             [--peg-width MM] [--peg-length MM] [--clearance MM] [--depth MM]
//                             [--max-angle DEG] [--force MIN,MAX] [--noise N,NM]
// Data: CSV with a header fx,fy,fz,mx,my,mz[,label][,run] (other columns are extra inputs), or
// SOM_PAK .dat. Maps: .json (ours), .cod (SOM_PAK), or a board image (read only; export writes
// it). Bad data: file, line and column (exit 3); bad options name the option (exit 2).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "host/exit_code.hpp"
#include "som/planar_peg.hpp"
#include "som/som_host.hpp"
#include "som/som_timing.hpp"

namespace {

using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitIoError;
using ftskill::host::kExitUsage;
namespace som = ftskill::som;
namespace sh = ftskill::somhost;

[[noreturn]] void usage(const std::string& option, const std::string& what) {
  throw CommandError(kExitUsage, option + ": " + what);
}

sh::Phase parse_phase(const std::string& option, const std::string& text) {
  std::vector<std::string> f;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) f.push_back(item);
  if (f.size() != 3) usage(option, "'" + text + "' is not STEPS,ALPHA,RADIUS");
  sh::Phase p;
  char* end = nullptr;
  const long long steps = std::strtoll(f[0].c_str(), &end, 10);
  if (*end != '\0' || steps < 0 || steps > 1000000000LL) usage(option, "steps '" + f[0] + "' is not an integer 0..1e9");
  p.steps = static_cast<std::uint32_t>(steps);
  p.alpha = std::strtod(f[1].c_str(), &end);
  if (*end != '\0' || !(p.alpha * 32768.0 >= 0.5) || p.alpha > 1.0)
    usage(option, "alpha '" + f[1] + "' is not in [1/32768, 1]");
  p.radius = std::strtod(f[2].c_str(), &end);
  if (*end != '\0' || !(p.radius >= 1.0) || p.radius > 64.0) usage(option, "radius '" + f[2] + "' is not in [1, 64]");
  return p;
}

struct Samples {
  sh::Dataset data;
  std::vector<std::vector<som::Component>> c;
  std::size_t clipped = 0;
};

Samples load(const std::vector<std::string>& files, const std::vector<std::string>& columns) {
  Samples s;
  for (const auto& f : files) sh::read_data(f, columns, s.data);
  if (s.data.x.empty()) throw CommandError(kExitBadInput, "no samples in " + files.front());
  return s;
}

void to_components(const sh::InputScaling& scale, Samples& s) {
  s.c.assign(s.data.x.size(), std::vector<som::Component>(s.data.columns.size()));
  for (std::size_t i = 0; i < s.data.x.size(); ++i) sh::to_components(scale, s.data.x[i], s.c[i].data(), s.clipped);
}

Samples load_for(const sh::HostMap& m, const std::vector<std::string>& files) {
  Samples s = load(files, m.columns);
  to_components(m.scale, s);
  return s;
}

std::string label_name(const sh::HostMap& m, som::Label l) { return l == som::kUnlabelled ? "" : m.label_names[l]; }

// Quantization error (mean distance, full scales) and topographic error (share of samples whose
// two best units are not lattice neighbours).
void quality(const sh::FirmwareMap& map, const Samples& s, double& qe, double& te) {
  double sum = 0;
  std::size_t bad = 0;
  for (const auto& x : s.c) {
    const sh::Winners w = sh::winners(map, x.data());
    sum += sh::distance_full_scales(w.best.squared_distance);
    if (w.second >= 0 && !sh::adjacent(map, w.best.unit, w.second)) ++bad;
  }
  qe = sum / static_cast<double>(s.c.size());
  te = static_cast<double>(bad) / static_cast<double>(s.c.size());
}

// ----- train -----

struct TrainOptions {
  std::vector<std::string> data;
  std::string size, topology = "rect", neighbourhood = "bubble", init = "random", init_map, order = "1000,0.05,10",
                    tune = "10000,0.02,3", scale = "fullscale", out;
  std::uint32_t seed = 1;
  double force_fs = 40.0, torque_fs = 2.0;
  double mz_fs = 0.0;  // Mz's own full scale (the board's third: `ftskill sim --full-scale F,M,MZ`); 0: torque_fs
  int sample_rate = 1000, window = 0;
};

int run_train(const TrainOptions& o) {
  sh::TrainSettings s;
  int w = 0, h = 0;
  {
    char x = 0;
    std::istringstream ss(o.size);
    if (!(ss >> w >> x >> h) || x != 'x' || !ss.eof() || w < 1 || h < 1 || w > 128 || h > 128) {
      usage("--size", "'" + o.size + "' is not WxH with 1..128 each");
    }
  }
  s.width = w;
  s.height = h;
  s.topology = o.topology == "hexa" ? som::Topology::kHexa : som::Topology::kRect;
  s.neighbourhood = o.neighbourhood == "gaussian" ? som::Neighbourhood::kGaussian : som::Neighbourhood::kBubble;
  s.init = o.init == "linear" ? sh::InitKind::kLinear : sh::InitKind::kRandom;
  s.order = parse_phase("--order", o.order);
  s.tune = parse_phase("--tune", o.tune);
  s.seed = o.seed;
  s.progress = isatty(STDERR_FILENO) != 0;
  const sh::ScaleKind kind = o.scale == "none"     ? sh::ScaleKind::kNone
                             : o.scale == "zscore" ? sh::ScaleKind::kZScore
                                                   : sh::ScaleKind::kFullScale;
  Samples d = load(o.data, {});
  sh::HostMap m;
  m.columns = d.data.columns;
  m.scaling = kind;
  m.scale = sh::fit_scaling(kind, d.data, o.force_fs, o.torque_fs);
  if (kind == sh::ScaleKind::kFullScale && o.mz_fs > 0) {
    for (std::size_t k = 0; k < m.columns.size(); ++k) {
      if (m.columns[k] == "mz") m.scale.full_scale[k] = o.mz_fs;
    }
  }
  m.force_full_scale_n = o.force_fs;
  m.torque_full_scale_nm = o.torque_fs;
  m.sample_rate_hz = o.sample_rate;
  m.window_ms = o.window;
  m.neighbourhood = s.neighbourhood;
  to_components(m.scale, d);
  const int n = static_cast<int>(m.columns.size());
  (void)m.map->reshape(
      som::Shape{static_cast<std::uint8_t>(w), static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(n), s.topology});
  if (!o.init_map.empty()) {
    const sh::HostMap start = sh::read_map(o.init_map);
    if (start.width() != w || start.height() != h || start.inputs() != n || start.map->shape().topology != s.topology) {
      usage("--init-map", o.init_map + " is " + std::to_string(start.width()) + " x " + std::to_string(start.height()) +
                              " x " + std::to_string(start.inputs()) +
                              ", not the --size, --topology and data's inputs");
    }
    for (int i = 0; i < m.map->units(); ++i) {
      sh::FirmwareMap::Input x{};
      for (int k = 0; k < n; ++k) x[k] = start.map->weights(static_cast<som::UnitIndex>(i))[k];
      (void)m.map->set_weights(static_cast<som::UnitIndex>(i), x);
    }
  } else {
    sh::initialise(*m.map, s.init, d.c, s.seed);
  }
  const double seconds = sh::train(*m.map, s, d.c);
  const std::uint64_t steps = static_cast<std::uint64_t>(s.order.steps) + s.tune.steps;
  double qe = 0, te = 0;
  quality(*m.map, d, qe, te);
  sh::write_map(m, o.out);
  std::printf(
      "map %d x %d %s, %d inputs (%s), %s, scale %s\n", w, h, o.topology.c_str(), n,
      [&] {
        std::string c;
        for (const auto& col : m.columns) c += (c.empty() ? "" : ",") + col;
        return c;
      }()
          .c_str(),
      o.neighbourhood.c_str(), o.scale.c_str());
  std::printf("samples %zu (clipped values %zu)\n", d.c.size(), d.clipped);
  std::printf("training %llu steps in %.3f s (%.3f us a step)\n", static_cast<unsigned long long>(steps), seconds,
              steps > 0 ? seconds * 1e6 / static_cast<double>(steps) : 0.0);
  std::printf("quantization error %.6f full scales, topographic error %.4f\n", qe, te);
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

// ----- label -----

struct LabelOptions {
  std::string map, out;
  std::vector<std::string> data;
  double mu = -1, mu_quantile = 0.99, mu_margin = 1.5;
  bool no_windows = false;
  double window_quantile = 0.01, window_margin_ms = 100, required_share = 0.9;
};

// The q quantile of sorted values (nearest rank).
double quantile_of_sorted(const std::vector<double>& v, double q) {
  const std::size_t at = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  return v[at];
}

// The regions' timing windows (seed 003 §5.2) from the labelling samples, whose winners now carry
// their labels: a region's window spans the times at which it won, from the `quantile` to the
// 1 - `quantile` quantile, widened by `margin_ms` on each side; it is required when it won in at
// least `required_share` of the runs. Times: sh::sample_times (t_ms, or the place in the run).
std::vector<som::RegionWindow> region_windows(const sh::HostMap& m, const Samples& d, double quantile, double margin_ms,
                                              double required_share) {
  const std::vector<double> t = sh::sample_times(d.data, m.sample_rate_hz);
  std::vector<std::vector<double>> times(m.label_names.size());
  std::vector<std::set<std::string>> runs_won(m.label_names.size());
  std::set<std::string> runs;
  for (std::size_t i = 0; i < d.c.size(); ++i) {
    if (d.data.label[i].empty()) continue;
    runs.insert(d.data.run[i]);
    const som::Label l = m.map->label(sh::winners(*m.map, d.c[i].data()).best.unit);
    if (l == som::kUnlabelled || l >= times.size()) continue;
    times[l].push_back(t[i]);
    runs_won[l].insert(d.data.run[i]);
  }
  std::vector<som::RegionWindow> w(m.label_names.size());
  for (std::size_t l = 0; l < times.size(); ++l) {
    if (times[l].empty()) continue;
    std::sort(times[l].begin(), times[l].end());
    const double lo = std::max(0.0, quantile_of_sorted(times[l], quantile) - margin_ms);
    const double hi = std::min(65535.0, quantile_of_sorted(times[l], 1.0 - quantile) + margin_ms);
    const bool required = static_cast<double>(runs_won[l].size()) >= required_share * static_cast<double>(runs.size());
    w[l] = som::RegionWindow{static_cast<std::uint16_t>(std::floor(lo)), static_cast<std::uint16_t>(std::ceil(hi)),
                             static_cast<std::uint8_t>(som::kWindowHolds | (required ? som::kWindowRequired : 0))};
  }
  return w;
}

int run_label(const LabelOptions& o) {
  sh::HostMap m = sh::read_map(o.map);
  const Samples d = load_for(m, o.data);
  if (!d.data.has_labels)
    throw CommandError(kExitBadInput, o.data.front() + ": no label column: labelling needs labelled samples");
  m.map->clear_labels();
  m.label_names.clear();
  std::vector<std::map<som::Label, std::size_t>> votes(m.map->units());
  std::vector<double> distances;
  for (std::size_t i = 0; i < d.c.size(); ++i) {
    if (d.data.label[i].empty()) continue;
    const som::Label l = m.label_index(d.data.label[i]);
    const sh::Winners w = sh::winners(*m.map, d.c[i].data());
    ++votes[w.best.unit][l];
    distances.push_back(std::sqrt(static_cast<double>(w.best.squared_distance)));
  }
  if (distances.empty()) throw CommandError(kExitBadInput, "no labelled sample in the data");
  int unlabelled = 0;
  std::vector<int> per_label(m.label_names.size(), 0);
  for (int u = 0; u < m.map->units(); ++u) {
    if (votes[u].empty()) {
      ++unlabelled;
      continue;
    }
    // The label of most samples; a tie goes to the label named first in the data.
    som::Label best = votes[u].begin()->first;
    for (const auto& [l, count] : votes[u]) {
      if (count > votes[u][best]) best = l;
    }
    (void)m.map->set_label(static_cast<som::UnitIndex>(u), best);
    ++per_label[best];
  }
  double mu_lsb = 0;
  std::string rule;
  if (o.mu >= 0) {
    mu_lsb = o.mu * 16384.0;
    rule = "set by --mu";
  } else {
    std::sort(distances.begin(), distances.end());
    mu_lsb = quantile_of_sorted(distances, o.mu_quantile) * o.mu_margin;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3g x the %.3g quantile of the best-match distances", o.mu_margin, o.mu_quantile);
    rule = buf;
  }
  m.map->set_unknown_threshold(static_cast<std::uint32_t>(std::min(4294967294.0, std::ceil(mu_lsb))));
  m.windows.clear();
  if (!o.no_windows) m.windows = region_windows(m, d, o.window_quantile, o.window_margin_ms, o.required_share);
  const std::string out = o.out.empty() ? o.map : o.out;
  sh::write_map(m, out);
  std::printf("labelled %d of %d units from %zu samples; unlabelled units %d\n", m.map->units() - unlabelled,
              m.map->units(), distances.size(), unlabelled);
  for (std::size_t l = 0; l < m.label_names.size(); ++l) {
    std::printf("  %-15s %d units", m.label_names[l].c_str(), per_label[l]);
    if (l < m.windows.size() && m.windows[l].holds()) {
      std::printf(", active %u-%u ms after first contact%s", m.windows[l].earliest_ms, m.windows[l].latest_ms,
                  m.windows[l].required() ? ", required" : "");
    }
    std::printf("\n");
  }
  std::printf("mu %.6f full scales (%u LSB): %s\n", m.map->unknown_threshold() / 16384.0, m.map->unknown_threshold(),
              rule.c_str());
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

// ----- eval -----

struct EvalOptions {
  std::string map, json;
  std::vector<std::string> data;
};

int run_eval(const EvalOptions& o) {
  const sh::HostMap m = sh::read_map(o.map);
  const Samples d = load_for(m, o.data);
  const sh::FirmwareMap& map = *m.map;
  double qe = 0, te = 0;
  quality(map, d, qe, te);
  std::size_t labelled = 0, correct = 0, unknown = 0;
  std::map<std::string, std::map<std::string, std::size_t>> confusion;
  // Per run: the summed activation of every unit (whole-sequence activation, seed 003 §3.3) and
  // the votes of the true labels.
  std::map<std::string, std::vector<std::uint64_t>> run_activation;
  std::map<std::string, std::map<std::string, std::size_t>> run_truth;
  std::map<std::string, std::pair<std::size_t, std::size_t>> run_unknown;  // samples, unknown
  // Per run: the regions' timing windows followed as the board follows a contact (som_timing.hpp).
  std::vector<som::RegionWindow> windows(m.windows);
  windows.resize(som::kMaxLabelNames);
  std::map<std::string, som::TimingWatch> timing;
  const std::vector<double> times = sh::sample_times(d.data, m.sample_rate_hz);
  std::vector<ftskill::Unorm> act(map.units());
  for (std::size_t i = 0; i < d.c.size(); ++i) {
    sh::FirmwareMap::Input x{};
    for (int k = 0; k < map.inputs(); ++k) x[k] = d.c[i][k];
    const som::Match best = map.best_match(x);
    const std::string predicted =
        best.unknown ? "unknown" : (best.label == som::kUnlabelled ? "unlabelled" : m.label_names[best.label]);
    if (best.unknown) ++unknown;
    auto& ru = run_unknown[d.data.run[i]];
    ++ru.first;
    if (best.unknown) ++ru.second;
    if (timing.count(d.data.run[i]) == 0) {
      som::TimingWatch& w = timing[d.data.run[i]];
      w.set_windows(windows.data(), static_cast<int>(std::min<std::size_t>(m.label_names.size(), som::kMaxLabelNames)));
      w.begin_contact();
    }
    (void)timing[d.data.run[i]].on_sample(static_cast<std::uint32_t>(std::min(4.0e9, times[i])),
                                          best.unknown ? som::kUnlabelled : best.label);
    (void)map.activations(x, 0, static_cast<som::UnitIndex>(map.units()), act.data());
    auto& sum = run_activation[d.data.run[i]];
    sum.resize(map.units(), 0);
    for (int u = 0; u < map.units(); ++u) sum[u] += act[u];
    const std::string& truth = d.data.label[i];
    if (truth.empty()) continue;
    ++labelled;
    if (predicted == truth) ++correct;
    ++confusion[truth][predicted];
    ++run_truth[d.data.run[i]][truth];
  }
  // Every run: its majority true label (none when unlabelled), the map's answer by whole-sequence
  // activation, and whether it is flagged unknown (more than half of its samples unknown).
  nlohmann::json run_results = nlohmann::json::array();
  std::size_t runs = 0, runs_correct = 0, runs_flagged = 0, runs_timing = 0;
  for (const auto& [run, counts] : run_unknown) {
    std::string truth;
    std::size_t most = 0;
    const auto tv = run_truth.find(run);
    if (tv != run_truth.end()) {
      for (const auto& [t, c] : tv->second) {
        if (c > most) {
          most = c;
          truth = t;
        }
      }
    }
    const auto& sum = run_activation[run];
    int best = -1;
    for (int u = 0; u < map.units(); ++u) {
      if (map.label(static_cast<som::UnitIndex>(u)) == som::kUnlabelled) continue;
      if (best < 0 || sum[u] > sum[best]) best = u;
    }
    const std::string answer = best < 0 ? "" : m.label_names[map.label(static_cast<som::UnitIndex>(best))];
    const bool flagged = 2 * counts.second > counts.first;
    if (flagged) ++runs_flagged;
    som::TimingWatch& watch = timing[run];
    (void)watch.end_contact();
    if (watch.alarmed()) ++runs_timing;
    if (!truth.empty()) {
      ++runs;
      if (answer == truth) ++runs_correct;
    }
    run_results.push_back({{"run", run},
                           {"label", truth},
                           {"answer", answer},
                           {"samples", counts.first},
                           {"unknown", counts.second},
                           {"flagged_unknown", flagged},
                           {"timing_outside", watch.counters().outside},
                           {"timing_skipped", watch.counters().skipped}});
  }
  const auto share = [](std::size_t a, std::size_t b) {
    return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b);
  };
  std::printf("samples %zu, labelled %zu, runs %zu\n", d.c.size(), labelled, runs);
  std::printf("quantization error %.6f full scales, topographic error %.4f\n", qe, te);
  std::printf("accuracy by sample %.2f%% (%zu/%zu), by run %.2f%% (%zu/%zu)\n", 100 * share(correct, labelled), correct,
              labelled, 100 * share(runs_correct, runs), runs_correct, runs);
  std::printf("unknown %.2f%% (%zu/%zu)\n", 100 * share(unknown, d.c.size()), unknown, d.c.size());
  std::printf("runs flagged unknown %zu/%zu (more than half of their samples unknown)\n", runs_flagged,
              run_unknown.size());
  if (!m.windows.empty()) {
    std::printf("runs with a timing alarm %zu/%zu (a region outside its window, or a required one skipped)\n",
                runs_timing, run_unknown.size());
  }
  if (!confusion.empty()) {
    std::vector<std::string> cols = m.label_names;
    cols.push_back("unlabelled");
    cols.push_back("unknown");
    std::printf("confusion (rows: true label, columns: map's answer)\n%-15s", "");
    for (const auto& c : cols) std::printf(" %10.10s", c.c_str());
    std::printf("\n");
    for (const auto& [t, row] : confusion) {
      std::printf("%-15s", t.c_str());
      for (const auto& c : cols) {
        const auto it = row.find(c);
        std::printf(" %10zu", it == row.end() ? std::size_t{0} : it->second);
      }
      std::printf("\n");
    }
  }
  if (!o.json.empty()) {
    nlohmann::json j;
    j["samples"] = d.c.size();
    j["labelled_samples"] = labelled;
    j["quantization_error"] = qe;
    j["topographic_error"] = te;
    j["accuracy_by_sample"] = share(correct, labelled);
    j["runs"] = runs;
    j["accuracy_by_run"] = share(runs_correct, runs);
    j["unknown_rate"] = share(unknown, d.c.size());
    j["runs_flagged_unknown"] = runs_flagged;
    j["runs_with_timing_alarm"] = runs_timing;
    j["run_results"] = run_results;
    j["confusion"] = confusion;
    std::ofstream f(o.json);
    if (!f) throw CommandError(kExitIoError, "--json: cannot write " + o.json);
    f << j.dump(1) << "\n";
  }
  return 0;
}

// ----- classify -----

int run_classify(const std::string& map_path, const std::string& data) {
  const sh::HostMap m = sh::read_map(map_path);
  const Samples d = load_for(m, {data});
  std::printf("unit_x,unit_y,label,distance,unknown\n");
  for (const auto& c : d.c) {
    sh::FirmwareMap::Input x{};
    for (int k = 0; k < m.inputs(); ++k) x[k] = c[k];
    const som::Match b = m.map->best_match(x);
    std::printf("%d,%d,%s,%.6f,%d\n", b.x, b.y, label_name(m, b.label).c_str(),
                sh::distance_full_scales(b.squared_distance), b.unknown ? 1 : 0);
  }
  return 0;
}

// ----- export -----

int run_export(const std::string& map_path, const std::string& board) {
  const sh::HostMap m = sh::read_map(map_path);
  const std::vector<std::uint8_t> image = sh::board_image(m);
  std::FILE* f = std::fopen(board.c_str(), "wb");
  if (f == nullptr) throw CommandError(kExitIoError, "--board: cannot write " + board);
  const bool ok = std::fwrite(image.data(), 1, image.size(), f) == image.size();
  if (std::fclose(f) != 0 || !ok) throw CommandError(kExitIoError, "--board: cannot write " + board);
  std::printf("board image %s: %zu bytes, %d x %d x %d, %zu labels, layout version %u\n", board.c_str(), image.size(),
              m.width(), m.height(), m.inputs(), m.label_names.size(), static_cast<unsigned>(som::kImageVersion));
  return 0;
}

// ----- plot -----

struct PlotOptions {
  std::string map, data, run, out;
};

// Unit positions on the plane: SOM_PAK's lattice (odd rows half a unit right, rows sqrt(3)/2
// apart when hexagonal), y downwards as in the seed's figures.
void position(const sh::FirmwareMap& map, int u, double& px, double& py) {
  const int w = map.shape().width;
  const bool hexa = map.shape().topology == som::Topology::kHexa;
  px = u % w + (hexa && (u / w) % 2 == 1 ? 0.5 : 0.0);
  py = -(u / w) * (hexa ? std::sqrt(3.0) / 2.0 : 1.0);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw CommandError(kExitIoError, "--out: cannot write " + path);
  f << text;
}

int run_plot(const PlotOptions& o) {
  const sh::HostMap m = sh::read_map(o.map);
  const sh::FirmwareMap& map = *m.map;
  if (std::system(("mkdir -p '" + o.out + "'").c_str()) != 0)
    throw CommandError(kExitIoError, "--out: cannot make " + o.out);
  // U-matrix: each unit's mean weight distance to its lattice neighbours, in full scales.
  std::string um, lab;
  for (int u = 0; u < map.units(); ++u) {
    double sum = 0;
    int count = 0;
    for (int v = 0; v < map.units(); ++v) {
      if (v == u || !sh::adjacent(map, u, v)) continue;
      sh::FirmwareMap::Input x{};
      for (int k = 0; k < map.inputs(); ++k) x[k] = map.weights(static_cast<som::UnitIndex>(v))[k];
      som::SquaredDistance d = 0;
      (void)map.squared_distance(x, static_cast<som::UnitIndex>(u), d);
      sum += sh::distance_full_scales(d);
      ++count;
    }
    double px = 0, py = 0;
    position(map, u, px, py);
    char line[160];
    std::snprintf(line, sizeof line, "%.3f %.3f %.6f\n", px, py, count > 0 ? sum / count : 0.0);
    um += line;
    const som::Label l = map.label(static_cast<som::UnitIndex>(u));
    std::snprintf(line, sizeof line, "%.3f %.3f %d %s\n", px, py, l == som::kUnlabelled ? -1 : static_cast<int>(l),
                  l == som::kUnlabelled ? "-" : m.label_names[l].c_str());
    lab += line;
  }
  write_text(o.out + "/umatrix.dat", um);
  write_text(o.out + "/labels.dat", lab);
  // Each label's name at the centre of its units.
  std::string names;
  for (std::size_t l = 0; l < m.label_names.size(); ++l) {
    double sx = 0, sy = 0;
    int count = 0;
    for (int u = 0; u < map.units(); ++u) {
      if (map.label(static_cast<som::UnitIndex>(u)) != l) continue;
      double px = 0, py = 0;
      position(map, u, px, py);
      sx += px;
      sy += py;
      ++count;
    }
    if (count == 0) continue;
    char line[96];
    std::snprintf(line, sizeof line, "%.3f %.3f %s\n", sx / count, sy / count, m.label_names[l].c_str());
    names += line;
  }
  write_text(o.out + "/label_names.dat", names.empty() ? "0 0 -\n" : names);
  const double size = std::max(1.0, 60.0 / std::max(m.width(), m.height()));
  char ps0[32];
  std::snprintf(ps0, sizeof ps0, "%.2f", size);
  const std::string label_layer =
      "plot 'labels.dat' using 1:2:($3 < 0 ? 1 : $3 + 2) with points pt 5 ps " + std::string(ps0) + " lc variable";
  std::string gp =
      "# Written by `ftskill som plot`; run `gnuplot plots.gp` in this folder to redraw.\n"
      "set terminal pngcairo size 900,700 noenhanced\nunset key\nset size ratio -1\n"
      "unset xtics\nunset ytics\nset border 0\nset linetype 1 lc rgb '#dddddd'\n";
  // One colour a label (gnuplot's own linetypes repeat after 8): hues a golden angle apart, two
  // lightnesses alternating, so neighbouring label numbers differ.
  for (std::size_t l = 0; l < m.label_names.size(); ++l) {
    const double h = std::fmod(static_cast<double>(l) * 0.618033988749895, 1.0) * 6.0;
    const double v = l % 2 == 0 ? 0.85 : 0.6, c = v * 0.85, x = c * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0));
    double r = 0, g = 0, b = 0;
    const int sector = static_cast<int>(h);
    if (sector == 0) { r = c; g = x; } else if (sector == 1) { r = x; g = c; } else if (sector == 2) { g = c; b = x; }
    else if (sector == 3) { g = x; b = c; } else if (sector == 4) { r = x; b = c; } else { r = c; b = x; }
    const double base = v - c;
    char lt[80];
    std::snprintf(lt, sizeof lt, "set linetype %zu lc rgb '#%02x%02x%02x'\n", l + 2,
                  static_cast<unsigned>(std::lround(255 * (r + base))), static_cast<unsigned>(std::lround(255 * (g + base))),
                  static_cast<unsigned>(std::lround(255 * (b + base))));
    gp += lt;
  }
  char ps[64];
  std::snprintf(ps, sizeof ps, "%.2f", size);
  gp +=
      "set output 'umatrix.png'\nset title 'U-matrix: mean distance to the neighbours (full scales)'\n"
      "set palette grey negative\nplot 'umatrix.dat' using 1:2:3 with points pt 5 ps " +
      std::string(ps) + " palette\n";
  gp += "set output 'labels.png'\nset title 'Labelled map (grey: unlabelled)'\n" + label_layer +
        ", "
        "'label_names.dat' using 1:2:3 with labels font ',11'\n";
  std::vector<std::string> pngs = {o.out + "/umatrix.png", o.out + "/labels.png"};
  if (!o.data.empty()) {
    const Samples d = load_for(m, {o.data});
    const std::string run = o.run.empty() ? d.data.run.front() : o.run;
    std::vector<std::uint64_t> sum(map.units(), 0);
    std::vector<ftskill::Unorm> act(map.units());
    std::string trace;
    std::size_t n = 0;
    for (std::size_t i = 0; i < d.c.size(); ++i) {
      if (d.data.run[i] != run) continue;
      sh::FirmwareMap::Input x{};
      for (int k = 0; k < map.inputs(); ++k) x[k] = d.c[i][k];
      (void)map.activations(x, 0, static_cast<som::UnitIndex>(map.units()), act.data());
      for (int u = 0; u < map.units(); ++u) sum[u] += act[u];
      const som::Match b = map.best_match(x);
      double px = 0, py = 0;
      position(map, b.unit, px, py);
      char line[96];
      std::snprintf(line, sizeof line, "%.3f %.3f %zu\n", px, py, n++);
      trace += line;
    }
    if (n == 0) usage("--run", "no run '" + run + "' in " + o.data);
    std::string activation;
    for (int u = 0; u < map.units(); ++u) {
      double px = 0, py = 0;
      position(map, u, px, py);
      char line[96];
      std::snprintf(line, sizeof line, "%.3f %.3f %.6f\n", px, py, static_cast<double>(sum[u]) / (32768.0 * n));
      activation += line;
    }
    write_text(o.out + "/activation.dat", activation);
    write_text(o.out + "/trace.dat", trace);
    gp += "set output 'activation.png'\nset title 'Activation of the sequence " + run +
          " (mean exp(-k d) a unit)'\n"
          "set palette grey negative\nplot 'activation.dat' using 1:2:3 with points pt 5 ps " +
          std::string(ps) + " palette\n";
    gp += "set output 'trace.png'\nset title 'Winner trace of " + run + " on the labelled map'\n" + label_layer +
          ", 'trace.dat' using 1:2 with linespoints lw 2 pt 7 ps 0.8 lc rgb '#000000'\n";
    pngs.push_back(o.out + "/activation.png");
    pngs.push_back(o.out + "/trace.png");
  }
  write_text(o.out + "/plots.gp", gp);
  const std::string cmd = "cd '" + o.out + "' && gnuplot plots.gp 2> gnuplot.log";
  if (std::system(cmd.c_str()) != 0) {
    throw CommandError(kExitIoError, "gnuplot failed; see " + o.out +
                                         "/gnuplot.log (plot needs gnuplot with pngcairo; Debian: gnuplot-nox)");
  }
  for (const auto& p : pngs) std::printf("wrote %s\n", p.c_str());
  return 0;
}

// ----- planar-states -----

struct PlanarOptions {
  std::string out;
  std::string states = "p1-p6";
  int samples = 200;
  std::uint64_t seed = 1;
  bool no_angle = false;
  sh::PlanarPegGeometry geometry;
  std::vector<double> force{2.0, 20.0};
  std::vector<double> noise{0.05, 0.002};
};

// "p1-p3" (every state from p1 to p3 and its mirror) or names ("p1,p4'"), comma separated.
std::vector<sh::PlanarState> parse_states(const std::string& text) {
  std::vector<sh::PlanarState> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto dash = item.find('-');
    if (dash != std::string::npos) {
      const auto lo = sh::parse_planar_state(item.substr(0, dash)), hi = sh::parse_planar_state(item.substr(dash + 1));
      if (!lo || !hi || lo->mirrored || hi->mirrored || hi->number < lo->number)
        usage("--states", "'" + item + "' is not a range pA-pB of p1..p6");
      for (int n = lo->number; n <= hi->number; ++n) {
        out.push_back({n, false});
        out.push_back({n, true});
      }
      continue;
    }
    const auto one = sh::parse_planar_state(item);
    if (!one) usage("--states", "'" + item + "' is not a state p1..p6 (a ' for the mirror)");
    out.push_back(*one);
  }
  if (out.empty()) usage("--states", "no state");
  return out;
}

int run_planar(PlanarOptions o) {
  if (o.force.size() != 2 || !(o.force[0] > 0) || !(o.force[1] >= o.force[0]))
    usage("--force", "wants MIN,MAX newtons with 0 < MIN <= MAX");
  if (o.noise.size() != 2 || !(o.noise[0] >= 0) || !(o.noise[1] >= 0)) usage("--noise", "wants N,NM, both >= 0");
  o.geometry.min_force_n = o.force[0];
  o.geometry.max_force_n = o.force[1];
  o.geometry.noise_n = o.noise[0];
  o.geometry.noise_nm = o.noise[1];
  const std::vector<sh::PlanarState> states = parse_states(o.states);
  std::mt19937_64 rng(o.seed);
  std::ostringstream csv;
  csv << (o.no_angle ? "fx,fy,fz,mx,my,mz,label\n" : "fx,fy,fz,mx,my,mz,angle,label\n");
  char line[160];
  for (const auto& st : states) {
    for (int i = 0; i < o.samples; ++i) {
      sh::PlanarSample s;
      try {
        s = sh::sample_planar_state(st, o.geometry, rng);
      } catch (const std::runtime_error& e) {
        throw CommandError(kExitUsage, e.what());
      }
      if (o.no_angle) {
        std::snprintf(line, sizeof line, "%.4f,0,%.4f,0,%.5f,0,%s\n", s.fx, s.fz, s.my, st.name().c_str());
      } else {
        std::snprintf(line, sizeof line, "%.4f,0,%.4f,0,%.5f,0,%.3f,%s\n", s.fx, s.fz, s.my, s.angle_deg,
                      st.name().c_str());
      }
      csv << line;
    }
  }
  write_text(o.out, csv.str());
  std::printf("planar peg: %zu states x %d samples -> %s\n", states.size(), o.samples, o.out.c_str());
  return 0;
}

}  // namespace

void register_som(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("som", "Self-organizing map (seed 003): train, label, eval, classify, export, plot, planar-states");
  cmd->require_subcommand(1);

  auto t = std::make_shared<TrainOptions>();
  CLI::App* train = cmd->add_subcommand("train", "Train a map on F/T samples (two phases, the board's integer update)");
  train->add_option("--data", t->data, "CSV (fx,fy,fz,mx,my,mz[,label][,run]) or SOM_PAK .dat files")
      ->required()
      ->check(CLI::ExistingFile);
  train->add_option("--size", t->size, "map size WxH, e.g. 22x15")->required();
  train->add_option("--topology", t->topology, "lattice")
      ->check(CLI::IsMember({"rect", "hexa"}))
      ->capture_default_str();
  train->add_option("--neighbourhood", t->neighbourhood, "neighbourhood function")
      ->check(CLI::IsMember({"bubble", "gaussian"}))
      ->capture_default_str();
  train->add_option("--init", t->init, "initial weights")
      ->check(CLI::IsMember({"random", "linear"}))
      ->capture_default_str();
  train->add_option("--init-map", t->init_map, "start from this map's weights instead (same shape)")
      ->check(CLI::ExistingFile);
  train->add_option("--order", t->order, "ordering phase STEPS,ALPHA,RADIUS (alpha -> 0, radius -> 1)")
      ->capture_default_str();
  train->add_option("--tune", t->tune, "tuning phase STEPS,ALPHA,RADIUS")->capture_default_str();
  train->add_option("--seed", t->seed, "seed of the initial weights and the sample order")->capture_default_str();
  train->add_option("--scale", t->scale, "input scaling")
      ->check(CLI::IsMember({"none", "fullscale", "zscore"}))
      ->capture_default_str();
  train->add_option("--force-full-scale", t->force_fs, "force full scale, N (--scale fullscale)")
      ->check(CLI::Range(0.001, 100000.0))
      ->capture_default_str();
  train->add_option("--torque-full-scale", t->torque_fs, "torque full scale, N m (--scale fullscale)")
      ->check(CLI::Range(0.001, 100000.0))
      ->capture_default_str();
  train->add_option("--mz-full-scale", t->mz_fs,
                    "Mz's own full scale, N m (--scale fullscale; 0: --torque-full-scale), as the board normalises it")
      ->check(CLI::Range(0.0, 100000.0))
      ->capture_default_str();
  train->add_option("--sample-rate", t->sample_rate, "sample rate of the data, Hz (kept with the map)")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  train->add_option("--window", t->window, "window from first contact of the data, ms, 0 whole run (kept with the map)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  train->add_option("--out", t->out, "map to write: .json or SOM_PAK .cod")->required();
  train->callback([t]() { ftskill::host::run_command("som train", [&] { return run_train(*t); }); });

  auto l = std::make_shared<LabelOptions>();
  CLI::App* label = cmd->add_subcommand("label", "Label the units by the majority of the samples they win; set mu");
  label->add_option("--map", l->map, "map (.json, .cod, board image)")->required()->check(CLI::ExistingFile);
  label->add_option("--data", l->data, "labelled samples")->required()->check(CLI::ExistingFile);
  label->add_option("--mu", l->mu, "unknown threshold in full scales (default: the rule of --mu-quantile, --mu-margin)")
      ->check(CLI::Range(0.0, 4.0));
  label->add_option("--mu-quantile", l->mu_quantile, "quantile of the labelling samples' best-match distances")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  label->add_option("--mu-margin", l->mu_margin, "factor on that quantile")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  label->add_flag("--no-windows", l->no_windows, "no timing windows for the regions");
  label->add_option("--window-quantile", l->window_quantile,
                    "a region's window spans this to 1 - this quantile of the times it won")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  label->add_option("--window-margin", l->window_margin_ms, "ms added on each side of a window")
      ->check(CLI::Range(0.0, 60000.0))
      ->capture_default_str();
  label->add_option("--required-share", l->required_share,
                    "a region won in at least this share of the runs is required (above 1: none)")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  label->add_option("--out", l->out, "map to write (default: --map itself)");
  label->callback([l]() { ftskill::host::run_command("som label", [&] { return run_label(*l); }); });

  auto e = std::make_shared<EvalOptions>();
  CLI::App* eval = cmd->add_subcommand(
      "eval", "Quantization and topographic error, accuracy by sample and run, unknown rate, confusion");
  eval->add_option("--map", e->map, "map")->required()->check(CLI::ExistingFile);
  eval->add_option("--data", e->data, "samples (labelled for the accuracy)")->required()->check(CLI::ExistingFile);
  eval->add_option("--json", e->json, "write the figures as JSON to FILE");
  eval->callback([e]() { ftskill::host::run_command("som eval", [&] { return run_eval(*e); }); });

  auto c = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* classify = cmd->add_subcommand("classify", "One CSV line a sample: unit_x,unit_y,label,distance,unknown");
  classify->add_option("--map", c->first, "map")->required()->check(CLI::ExistingFile);
  classify->add_option("--data", c->second, "samples")->required()->check(CLI::ExistingFile);
  classify->callback(
      [c]() { ftskill::host::run_command("som classify", [&] { return run_classify(c->first, c->second); }); });

  auto x = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* exp = cmd->add_subcommand("export", "Write the map's board image (versioned, CRC-32)");
  exp->add_option("--map", x->first, "map")->required()->check(CLI::ExistingFile);
  exp->add_option("--board", x->second, "board image to write")->required();
  exp->callback([x]() { ftskill::host::run_command("som export", [&] { return run_export(x->first, x->second); }); });

  auto p = std::make_shared<PlotOptions>();
  CLI::App* plot =
      cmd->add_subcommand("plot", "PNG: U-matrix, labelled map; with --data the activation and winner trace of a run");
  plot->add_option("--map", p->map, "map")->required()->check(CLI::ExistingFile);
  plot->add_option("--data", p->data, "samples of a sequence")->check(CLI::ExistingFile);
  plot->add_option("--run", p->run, "the run to draw (default: the data's first)");
  plot->add_option("--out", p->out, "folder for the PNGs, the data and plots.gp")->required();
  plot->callback([p]() { ftskill::host::run_command("som plot", [&] { return run_plot(*p); }); });

  auto q = std::make_shared<PlanarOptions>();
  CLI::App* planar = cmd->add_subcommand(
      "planar-states", "Samples of the planar peg's contact states p1-p6 and mirrors (seed 003 section 4) as CSV");
  planar->add_option("--out", q->out, "CSV to write: fx,fy,fz,mx,my,mz,angle,label")->required();
  planar->add_option("--states", q->states, "states: a range p1-p6 (with mirrors) or names p1,p4' ...")
      ->capture_default_str();
  planar->add_option("--samples", q->samples, "samples a state")->check(CLI::Range(1, 1000000))->capture_default_str();
  planar->add_option("--seed", q->seed, "seed of the configurations, forces and noise")->capture_default_str();
  planar->add_option("--peg-width", q->geometry.peg_width_mm, "peg width, mm")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  planar->add_option("--peg-length", q->geometry.peg_length_mm, "peg length, the sensor above its bottom face, mm")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  planar->add_option("--clearance", q->geometry.clearance_mm, "hole width minus peg width, mm")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  planar->add_option("--depth", q->geometry.hole_depth_mm, "hole depth, mm")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  planar->add_option("--max-angle", q->geometry.max_angle_deg, "largest peg angle from vertical, degrees")
      ->check(CLI::Range(0.0, 45.0))
      ->capture_default_str();
  planar->add_flag("--no-angle", q->no_angle, "leave out the angle column (F/T only)");
  planar->add_option("--force", q->force, "MIN,MAX contact force a contact, N")->delimiter(',')->expected(2);
  planar->add_option("--noise", q->noise, "N,NM: sensor noise sigma")->delimiter(',')->expected(2);
  planar->callback([q]() { ftskill::host::run_command("som planar-states", [&] { return run_planar(*q); }); });
}
