// ports/linux/som/som_host.hpp — the host side of the self-organizing map (`ftskill som`): data
// files, input scaling, map files (our JSON, SOM_PAK .cod, the board image), training and the
// quality figures. Host only (heap, exceptions, doubles for the figures).
//
// The map itself is the firmware's (firmware/som/som.hpp) at a host capacity of 128 x 128 units of
// 8 inputs: training runs the board's integer update, so a map trained here is bit for bit the map
// the board would train from the same samples in the same order, and what `classify` says is what
// the board says (docs/som.md, "Training on the host").
//
// Errors: every function that reads a file or a value throws host::CommandError naming the file,
// line and column (kExitBadInput), or the option (kExitUsage).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "som/som.hpp"
#include "som/som_image.hpp"

namespace ftskill::somhost {

using FirmwareMap = som::SelfOrganizingMap<128, 128, 8>;
constexpr int kMaxInputs = 8;

// ----- data -----

// Samples of one or more files: the input columns (fx..mz first, then extras), and per sample
// its values, its label (empty: none), its run (file name, plus the run column when present) and
// its time after the run's first contact sample (the t_ms column; -1 without one).
struct Dataset {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> x;
  std::vector<std::string> label;
  std::vector<std::string> run;
  std::vector<double> t_ms;
  bool has_labels = false;
};

// Sample i's time after its run's first sample, ms: its t_ms, or its place in the run at the
// map's sample rate (samples of a run are consecutive). One pass; the runs in any order.
std::vector<double> sample_times(const Dataset& d, int sample_rate_hz);

// Reads CSV (a header with fx,fy,fz,mx,my,mz, optional label, run and t_ms columns, any other
// column an extra input) or SOM_PAK .dat (by the extension .dat: first line the dimension, then one vector a
// line, an optional label last). `want_columns`, when not empty, are the columns the map was
// trained on: the file must have them (a CSV may hold them in any order; a .dat is taken in
// order). Appends to `out`, whose columns must then be the same. Empty lines and lines starting
// with '#' are skipped.
void read_data(const std::string& path, const std::vector<std::string>& want_columns, Dataset& out);

// ----- scaling -----

enum class ScaleKind { kNone, kFullScale, kZScore };
const char* to_string(ScaleKind k);

// component = 16384 (v - centre) / full_scale, clipped to the component range. Centres and full
// scales are in the input's unit, rounded to thousandths (what the board image carries).
struct InputScaling {
  std::vector<double> centre;
  std::vector<double> full_scale;
};

// The scaling of `kind` for the data: none (centre 0, full scale 1: the values are already in full
// scales), fullscale (forces / force_full_scale_n, moments / torque_full_scale_nm, an extra input
// by the largest |v| in the data), zscore (centre the mean, full scale 4 standard deviations).
InputScaling fit_scaling(ScaleKind kind, const Dataset& d, double force_full_scale_n, double torque_full_scale_nm);
// The components of sample i; counts the clipped values in `clipped`.
void to_components(const InputScaling& s, const std::vector<double>& x, som::Component* out, std::size_t& clipped);

// ----- maps -----

struct HostMap {
  std::unique_ptr<FirmwareMap> map = std::make_unique<FirmwareMap>();
  som::Neighbourhood neighbourhood = som::Neighbourhood::kBubble;  // as trained
  std::vector<std::string> columns;
  ScaleKind scaling = ScaleKind::kNone;
  InputScaling scale;
  double force_full_scale_n = 40.0;
  double torque_full_scale_nm = 2.0;
  int sample_rate_hz = 1000;
  int window_ms = 0;
  std::vector<std::string> label_names;  // label l of a unit names label_names[l]
  std::vector<som::RegionWindow> windows;  // label l's timing window (none when shorter)

  int width() const { return map->shape().width; }
  int height() const { return map->shape().height; }
  int inputs() const { return map->inputs(); }
  // The label index of a name, added when new (at most 254 names).
  som::Label label_index(const std::string& name);
};

// Reads a map: .json (ours), .cod (SOM_PAK), anything else as a board image (its magic decides).
HostMap read_map(const std::string& path);
// Writes a map: .cod as SOM_PAK's code file (weights as fractions of a full scale, the label
// name after a labelled unit), anything else as our JSON.
void write_map(const HostMap& m, const std::string& path);
// The board image of the map (som_image.hpp); throws when it does not fit the board's 32 x 32 x 8
// or its label table.
std::vector<std::uint8_t> board_image(const HostMap& m);

// ----- training -----

struct Phase {
  std::uint32_t steps = 0;
  double alpha = 0;
  double radius = 1;
};
enum class InitKind { kRandom, kLinear };

struct TrainSettings {
  int width = 22, height = 15;
  som::Topology topology = som::Topology::kRect;
  som::Neighbourhood neighbourhood = som::Neighbourhood::kBubble;
  InitKind init = InitKind::kRandom;
  Phase order{1000, 0.05, 10};
  Phase tune{10000, 0.02, 3};
  std::uint32_t seed = 1;
  bool progress = false;  // a progress bar on stderr
};

// Sets the initial weights: random (each component uniform between its smallest and largest
// value in the data, SOM_PAK's randinit) or linear (along the data's two principal axes, SOM_PAK's
// lininit). The map must have its shape.
void initialise(FirmwareMap& map, InitKind kind, const std::vector<std::vector<som::Component>>& data,
                std::uint32_t seed);
// Both phases, each a pass over a shuffled order of the samples, reshuffled when used up.
// Returns the seconds spent in the updates.
double train(FirmwareMap& map, const TrainSettings& s, const std::vector<std::vector<som::Component>>& data);

// ----- figures -----

// Best and second-best unit of a sample (first wins ties), and the distance to the best.
struct Winners {
  som::Match best;
  int second = -1;
};
Winners winners(const FirmwareMap& map, const som::Component* x);
// Lattice neighbours: at lattice distance 1 or less (4 neighbours rect, 6 hexa).
bool adjacent(const FirmwareMap& map, int a, int b);

double distance_full_scales(som::SquaredDistance d2);

}  // namespace ftskill::somhost
