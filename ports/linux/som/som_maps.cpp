// ports/linux/som/som_maps.cpp — map files: our JSON, SOM_PAK's .cod, the board image.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"
#include "som/som_host.hpp"

namespace ftskill::somhost {

using host::CommandError;
using nlohmann::json;

namespace {

const char* const kWrench[6] = {"fx", "fy", "fz", "mx", "my", "mz"};

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw CommandError(host::kExitBadInput, path + ": " + what);
}
[[noreturn]] void bad_at(const std::string& path, std::size_t line, std::size_t column, const std::string& what) {
  bad(path, "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + what);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void shape(const std::string& path, HostMap& m, int w, int h, int n, som::Topology t) {
  if (w < 1 || w > 128 || h < 1 || h > 128 || n < 1 || n > kMaxInputs) {
    bad(path, std::to_string(w) + " x " + std::to_string(h) + " x " + std::to_string(n) +
                  " is outside the host's 1..128 x 1..128 units of 1..8 inputs");
  }
  (void)m.map->reshape(
      som::Shape{static_cast<std::uint8_t>(w), static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(n), t});
}

void default_columns(HostMap& m, int n) {
  m.columns.clear();
  for (int k = 0; k < n; ++k) m.columns.push_back(k < 6 ? kWrench[k] : "x" + std::to_string(k + 1));
  m.scale.centre.assign(n, 0.0);
  m.scale.full_scale.assign(n, 1.0);
  m.scaling = ScaleKind::kNone;
}

HostMap read_json(const std::string& path, std::ifstream& in) {
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    bad(path, std::string("not JSON: ") + e.what());
  }
  HostMap m;
  try {
    if (j.at("format").get<std::string>() != "ftskill-som-map") bad(path, "'format' is not ftskill-som-map");
    if (j.at("version").get<int>() != 1)
      bad(path, "map format version " + std::to_string(j.at("version").get<int>()) + ", this build reads 1");
    const std::string topo = j.at("topology").get<std::string>();
    if (topo != "rect" && topo != "hexa") bad(path, "'topology' is '" + topo + "', not rect or hexa");
    const std::string nb = j.at("neighbourhood").get<std::string>();
    if (nb != "bubble" && nb != "gaussian") bad(path, "'neighbourhood' is '" + nb + "', not bubble or gaussian");
    const auto& inputs = j.at("inputs");
    const int n = static_cast<int>(inputs.size());
    shape(path, m, j.at("width").get<int>(), j.at("height").get<int>(), n,
          topo == "rect" ? som::Topology::kRect : som::Topology::kHexa);
    m.neighbourhood = nb == "bubble" ? som::Neighbourhood::kBubble : som::Neighbourhood::kGaussian;
    const std::string sc = j.at("scaling").get<std::string>();
    if (sc == "none") {
      m.scaling = ScaleKind::kNone;
    } else if (sc == "fullscale") {
      m.scaling = ScaleKind::kFullScale;
    } else if (sc == "zscore") {
      m.scaling = ScaleKind::kZScore;
    } else {
      bad(path, "'scaling' is '" + sc + "'");
    }
    for (const auto& in_k : inputs) {
      m.columns.push_back(in_k.at("name").get<std::string>());
      m.scale.centre.push_back(in_k.at("centre").get<double>());
      const double fs = in_k.at("full_scale").get<double>();
      if (!(fs > 0)) bad(path, "input '" + m.columns.back() + "': full_scale must be > 0");
      m.scale.full_scale.push_back(fs);
    }
    m.force_full_scale_n = j.at("force_full_scale_n").get<double>();
    m.torque_full_scale_nm = j.at("torque_full_scale_nm").get<double>();
    m.sample_rate_hz = j.at("sample_rate_hz").get<int>();
    m.window_ms = j.at("window_ms").get<int>();
    const double k = j.at("k").get<double>();
    if (k < 0 || k * 256 > 65535) bad(path, "'k' outside 0..255");
    m.map->set_activation_steepness(static_cast<std::uint16_t>(std::lround(k * 256)));
    if (!j.at("mu_lsb").is_null()) m.map->set_unknown_threshold(j.at("mu_lsb").get<std::uint32_t>());
    for (const auto& l : j.at("labels")) m.label_names.push_back(l.get<std::string>());
    if (m.label_names.size() > 254) bad(path, "more than 254 labels");
    // The regions' timing windows (optional: a map labelled without them has none).
    if (j.contains("windows")) {
      m.windows.assign(m.label_names.size(), som::RegionWindow{});
      for (const auto& w : j.at("windows")) {
        const std::string name = w.at("label").get<std::string>();
        const auto it = std::find(m.label_names.begin(), m.label_names.end(), name);
        if (it == m.label_names.end()) bad(path, "window of '" + name + "', which is no label");
        const int earliest = w.at("earliest_ms").get<int>(), latest = w.at("latest_ms").get<int>();
        if (earliest < 0 || latest < earliest || latest > 65535)
          bad(path, "window of '" + name + "': earliest_ms and latest_ms must satisfy 0 <= earliest <= latest <= 65535");
        m.windows[it - m.label_names.begin()] = som::RegionWindow{
            static_cast<std::uint16_t>(earliest), static_cast<std::uint16_t>(latest),
            static_cast<std::uint8_t>(som::kWindowHolds | (w.at("required").get<bool>() ? som::kWindowRequired : 0))};
      }
    }
    const auto& units = j.at("units");
    if (static_cast<int>(units.size()) != m.map->units()) {
      bad(path, std::to_string(units.size()) + " units, the shape has " + std::to_string(m.map->units()));
    }
    for (int i = 0; i < m.map->units(); ++i) {
      const auto& u = units[i];
      const auto& w = u.at("weights");
      if (static_cast<int>(w.size()) != n)
        bad(path, "unit " + std::to_string(i) + ": " + std::to_string(w.size()) + " weights");
      FirmwareMap::Input x{};
      for (int c = 0; c < n; ++c) {
        const int v = w[c].get<int>();
        if (!som::component_valid(v))
          bad(path, "unit " + std::to_string(i) + ": weight " + std::to_string(v) + " outside -16384..16383");
        x[c] = static_cast<som::Component>(v);
      }
      (void)m.map->set_weights(static_cast<som::UnitIndex>(i), x);
      if (!u.at("label").is_null()) {
        const int l = u.at("label").get<int>();
        if (l < 0 || l >= static_cast<int>(m.label_names.size()))
          bad(path, "unit " + std::to_string(i) + ": label " + std::to_string(l) + " has no name");
        (void)m.map->set_label(static_cast<som::UnitIndex>(i), static_cast<som::Label>(l));
      }
    }
  } catch (const json::exception& e) {
    bad(path, std::string("missing or wrong field: ") + e.what());
  }
  return m;
}

HostMap read_cod(const std::string& path, std::ifstream& in) {
  HostMap m;
  std::string line;
  std::size_t line_no = 0;
  int n = 0, unit = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = host::trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::istringstream ss(t);
    std::vector<std::string> tok{std::istream_iterator<std::string>(ss), std::istream_iterator<std::string>()};
    if (n == 0) {
      if (tok.size() < 5)
        bad_at(path, line_no, tok.size() + 1, "a header 'DIM TOPOLOGY XDIM YDIM NEIGHBOURHOOD' has 5 fields");
      const int dim = std::atoi(tok[0].c_str()), w = std::atoi(tok[2].c_str()), h = std::atoi(tok[3].c_str());
      if (tok[1] != "rect" && tok[1] != "hexa")
        bad_at(path, line_no, 2, "topology '" + tok[1] + "' is not rect or hexa");
      if (tok[4] != "bubble" && tok[4] != "gaussian")
        bad_at(path, line_no, 5, "neighbourhood '" + tok[4] + "' is not bubble or gaussian");
      if (dim < 1 || dim > kMaxInputs) bad_at(path, line_no, 1, "dimension '" + tok[0] + "' is not 1..8");
      shape(path, m, w, h, dim, tok[1] == "rect" ? som::Topology::kRect : som::Topology::kHexa);
      m.neighbourhood = tok[4] == "bubble" ? som::Neighbourhood::kBubble : som::Neighbourhood::kGaussian;
      n = dim;
      default_columns(m, n);
      continue;
    }
    if (unit >= m.map->units()) bad_at(path, line_no, 1, "more units than " + std::to_string(m.map->units()));
    if (static_cast<int>(tok.size()) < n)
      bad_at(path, line_no, tok.size() + 1, std::to_string(tok.size()) + " values, expected " + std::to_string(n));
    FirmwareMap::Input x{};
    for (int k = 0; k < n; ++k) {
      char* end = nullptr;
      const double v = std::strtod(tok[k].c_str(), &end);
      if (*end != '\0' || !std::isfinite(v)) bad_at(path, line_no, k + 1, "'" + tok[k] + "' is not a number");
      const double c = std::round(v * 16384.0);
      if (!som::component_valid(static_cast<std::int32_t>(std::fmax(-1e9, std::fmin(1e9, c))))) {
        bad_at(path, line_no, k + 1, "weight " + tok[k] + " is outside [-1, 1) full scale (the map's component range)");
      }
      x[k] = static_cast<som::Component>(c);
    }
    (void)m.map->set_weights(static_cast<som::UnitIndex>(unit), x);
    if (static_cast<int>(tok.size()) > n)
      (void)m.map->set_label(static_cast<som::UnitIndex>(unit), m.label_index(tok[n]));
    ++unit;
  }
  if (n == 0) bad(path, "no header line");
  if (unit != m.map->units())
    bad(path, std::to_string(unit) + " units, the header says " + std::to_string(m.map->units()));
  return m;
}

HostMap read_image(const std::string& path, std::ifstream& in) {
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  auto board = std::make_unique<som::SelfOrganizingMap<32, 32, 8>>();
  som::ImageDescription d;
  const som::ImageRefusal r = som::decode_image(bytes.data(), bytes.size(), *board, d);
  if (r != som::ImageRefusal::kNone)
    bad(path, std::string("not a map image the board would take: ") + som::to_string(r));
  HostMap m;
  const som::Shape s = board->shape();
  shape(path, m, s.width, s.height, s.inputs, s.topology);
  m.scaling = d.scaling == som::Scaling::kNone     ? ScaleKind::kNone
              : d.scaling == som::Scaling::kZScore ? ScaleKind::kZScore
                                                   : ScaleKind::kFullScale;
  default_columns(m, s.inputs);
  for (int k = 0; k < s.inputs; ++k) {
    m.scale.centre[k] = d.input[k].centre_milli / 1000.0;
    m.scale.full_scale[k] = d.input[k].full_scale_milli / 1000.0;
  }
  m.force_full_scale_n = d.force_full_scale_mn / 1000.0;
  m.torque_full_scale_nm = d.torque_full_scale_mnm / 1000.0;
  m.sample_rate_hz = d.sample_rate_hz;
  m.window_ms = d.window_ms;
  for (int l = 0; l < d.label_count; ++l) {
    m.label_names.emplace_back(d.label_names[l]);
    m.windows.push_back(d.window[l]);
  }
  for (int i = 0; i < board->units(); ++i) {
    FirmwareMap::Input x{};
    for (int k = 0; k < s.inputs; ++k) x[k] = board->weights(static_cast<som::UnitIndex>(i))[k];
    (void)m.map->set_weights(static_cast<som::UnitIndex>(i), x);
    (void)m.map->set_label(static_cast<som::UnitIndex>(i), board->label(static_cast<som::UnitIndex>(i)));
  }
  m.map->set_unknown_threshold(board->unknown_threshold());
  m.map->set_activation_steepness(board->activation_steepness());
  return m;
}

}  // namespace

som::Label HostMap::label_index(const std::string& name) {
  for (std::size_t l = 0; l < label_names.size(); ++l) {
    if (label_names[l] == name) return static_cast<som::Label>(l);
  }
  if (label_names.size() >= 254) throw CommandError(host::kExitBadInput, "more than 254 labels");
  label_names.push_back(name);
  return static_cast<som::Label>(label_names.size() - 1);
}

HostMap read_map(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(host::kExitBadInput, "cannot read " + path);
  if (ends_with(path, ".json")) return read_json(path, in);
  if (ends_with(path, ".cod")) return read_cod(path, in);
  return read_image(path, in);
}

void write_map(const HostMap& m, const std::string& path) {
  const FirmwareMap& map = *m.map;
  const int n = map.inputs();
  std::string text;
  if (ends_with(path, ".cod")) {
    char buf[64];
    text = std::to_string(n) + (map.shape().topology == som::Topology::kRect ? " rect " : " hexa ") +
           std::to_string(m.width()) + " " + std::to_string(m.height()) +
           (m.neighbourhood == som::Neighbourhood::kBubble ? " bubble\n" : " gaussian\n");
    for (int i = 0; i < map.units(); ++i) {
      const som::Component* w = map.weights(static_cast<som::UnitIndex>(i));
      for (int k = 0; k < n; ++k) {
        // %.9g of c / 16384 is exact (a binary fraction of at most 15 significant bits).
        std::snprintf(buf, sizeof buf, k == 0 ? "%.9g" : " %.9g", w[k] / 16384.0);
        text += buf;
      }
      const som::Label l = map.label(static_cast<som::UnitIndex>(i));
      if (l != som::kUnlabelled) text += " " + m.label_names[l];
      text += "\n";
    }
  } else {
    json j;
    j["format"] = "ftskill-som-map";
    j["version"] = 1;
    j["width"] = m.width();
    j["height"] = m.height();
    j["topology"] = map.shape().topology == som::Topology::kRect ? "rect" : "hexa";
    j["neighbourhood"] = m.neighbourhood == som::Neighbourhood::kBubble ? "bubble" : "gaussian";
    j["scaling"] = to_string(m.scaling);
    json inputs = json::array();
    for (int k = 0; k < n; ++k)
      inputs.push_back({{"name", m.columns[k]}, {"centre", m.scale.centre[k]}, {"full_scale", m.scale.full_scale[k]}});
    j["inputs"] = inputs;
    j["force_full_scale_n"] = m.force_full_scale_n;
    j["torque_full_scale_nm"] = m.torque_full_scale_nm;
    j["sample_rate_hz"] = m.sample_rate_hz;
    j["window_ms"] = m.window_ms;
    j["k"] = map.activation_steepness() / 256.0;
    j["mu_lsb"] = map.unknown_threshold() == som::kNoThreshold ? json(nullptr) : json(map.unknown_threshold());
    j["labels"] = m.label_names;
    json windows = json::array();
    for (std::size_t l = 0; l < m.windows.size() && l < m.label_names.size(); ++l) {
      if (!m.windows[l].holds()) continue;
      windows.push_back({{"label", m.label_names[l]},
                         {"earliest_ms", m.windows[l].earliest_ms},
                         {"latest_ms", m.windows[l].latest_ms},
                         {"required", m.windows[l].required()}});
    }
    if (!windows.empty()) j["windows"] = windows;
    json units = json::array();
    for (int i = 0; i < map.units(); ++i) {
      const som::Component* w = map.weights(static_cast<som::UnitIndex>(i));
      const som::Label l = map.label(static_cast<som::UnitIndex>(i));
      units.push_back({{"x", i % m.width()},
                       {"y", i / m.width()},
                       {"label", l == som::kUnlabelled ? json(nullptr) : json(l)},
                       {"weights", std::vector<int>(w, w + n)}});
    }
    j["units"] = units;
    text = j.dump(1) + "\n";
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw CommandError(host::kExitIoError, "cannot write " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw CommandError(host::kExitIoError, "cannot write " + path);
}

std::vector<std::uint8_t> board_image(const HostMap& m) {
  if (m.width() > 32 || m.height() > 32) {
    throw CommandError(host::kExitBadInput, "a " + std::to_string(m.width()) + " x " + std::to_string(m.height()) +
                                                " map does not fit the board's 32 x 32 units");
  }
  if (m.label_names.size() > static_cast<std::size_t>(som::kMaxLabelNames)) {
    throw CommandError(host::kExitBadInput, std::to_string(m.label_names.size()) + " labels, the board's table holds " +
                                                std::to_string(som::kMaxLabelNames));
  }
  auto board = std::make_unique<som::SelfOrganizingMap<32, 32, 8>>();
  (void)board->reshape(m.map->shape());
  for (int i = 0; i < m.map->units(); ++i) {
    som::SelfOrganizingMap<32, 32, 8>::Input x{};
    for (int k = 0; k < m.inputs(); ++k) x[k] = m.map->weights(static_cast<som::UnitIndex>(i))[k];
    (void)board->set_weights(static_cast<som::UnitIndex>(i), x);
    (void)board->set_label(static_cast<som::UnitIndex>(i), m.map->label(static_cast<som::UnitIndex>(i)));
  }
  board->set_unknown_threshold(m.map->unknown_threshold());
  board->set_activation_steepness(m.map->activation_steepness());
  som::ImageDescription d;
  d.scaling = m.scaling == ScaleKind::kNone     ? som::Scaling::kNone
              : m.scaling == ScaleKind::kZScore ? som::Scaling::kZScore
                                                : som::Scaling::kFullScales;
  d.force_full_scale_mn = static_cast<std::uint32_t>(std::lround(m.force_full_scale_n * 1000));
  d.torque_full_scale_mnm = static_cast<std::uint32_t>(std::lround(m.torque_full_scale_nm * 1000));
  d.sample_rate_hz = static_cast<std::uint16_t>(m.sample_rate_hz);
  d.window_ms = static_cast<std::uint16_t>(m.window_ms);
  for (int k = 0; k < m.inputs(); ++k) {
    d.input[k].centre_milli = static_cast<std::int32_t>(std::lround(m.scale.centre[k] * 1000));
    d.input[k].full_scale_milli = static_cast<std::uint32_t>(std::lround(m.scale.full_scale[k] * 1000));
  }
  d.label_count = static_cast<std::uint8_t>(m.label_names.size());
  for (std::size_t l = 0; l < m.label_names.size(); ++l) {
    if (m.label_names[l].size() >= som::kLabelNameBytes || !som::label_name_valid(m.label_names[l].c_str())) {
      throw CommandError(host::kExitBadInput,
                         "label '" + m.label_names[l] + "': the board takes 1..15 printable characters");
    }
    std::snprintf(d.label_names[l], som::kLabelNameBytes, "%s", m.label_names[l].c_str());
    if (l < m.windows.size()) d.window[l] = m.windows[l];
  }
  std::vector<std::uint8_t> out(som::image_size(m.width(), m.height(), m.inputs(), d.label_count));
  std::size_t written = 0;
  const Status s = som::encode_image(*board, d, out.data(), out.size(), written);
  if (s != Status::kOk)
    throw CommandError(host::kExitBadInput, std::string("the map has no board image: ") + to_string(s));
  return out;
}

}  // namespace ftskill::somhost
