// ports/linux/som/som_data.cpp — data files (CSV with a header, SOM_PAK .dat) and input scaling.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "host/csv_fields.hpp"
#include "host/exit_code.hpp"
#include "som/som_host.hpp"

namespace ftskill::somhost {

using host::CommandError;

namespace {

const char* const kWrench[6] = {"fx", "fy", "fz", "mx", "my", "mz"};

[[noreturn]] void bad(const std::string& path, std::size_t line, std::size_t column, const std::string& what) {
  throw CommandError(host::kExitBadInput,
                     path + ": line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + what);
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(v);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void check_columns(const std::string& path, const std::vector<std::string>& cols, Dataset& out) {
  if (cols.size() > static_cast<std::size_t>(kMaxInputs)) {
    bad(path, 1, kMaxInputs + 1, std::to_string(cols.size()) + " input columns, at most " + std::to_string(kMaxInputs));
  }
  if (out.columns.empty()) {
    out.columns = cols;
  } else if (out.columns != cols) {
    bad(path, 1, 1, "other input columns than the files before it");
  }
}

void read_dat(const std::string& path, std::ifstream& in, const std::vector<std::string>& want, Dataset& out) {
  std::string line;
  std::size_t line_no = 0;
  int dim = 0;
  const std::string run = base_name(path);
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = host::trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::istringstream ss(t);
    std::vector<std::string> tok;
    std::string s;
    while (ss >> s) tok.push_back(s);
    if (dim == 0) {
      char* end = nullptr;
      const long n = std::strtol(tok[0].c_str(), &end, 10);
      if (*end != '\0' || n < 1 || n > kMaxInputs) {
        bad(path, line_no, 1, "'" + tok[0] + "' is not a dimension 1.." + std::to_string(kMaxInputs));
      }
      dim = static_cast<int>(n);
      std::vector<std::string> cols = want;
      if (cols.empty()) {
        for (int k = 0; k < dim; ++k) cols.push_back(k < 6 ? kWrench[k] : "x" + std::to_string(k + 1));
      } else if (static_cast<int>(cols.size()) != dim) {
        bad(path, line_no, 1,
            "dimension " + std::to_string(dim) + ", the map has " + std::to_string(cols.size()) + " inputs");
      }
      check_columns(path, cols, out);
      continue;
    }
    if (static_cast<int>(tok.size()) < dim) {
      bad(path, line_no, tok.size() + 1, std::to_string(tok.size()) + " values, expected " + std::to_string(dim));
    }
    std::vector<double> x(dim);
    for (int k = 0; k < dim; ++k) {
      if (!parse_double(tok[k], x[k])) bad(path, line_no, k + 1, "'" + tok[k] + "' is not a number");
    }
    out.x.push_back(std::move(x));
    out.label.push_back(static_cast<int>(tok.size()) > dim ? tok[dim] : "");
    if (static_cast<int>(tok.size()) > dim) out.has_labels = true;
    out.run.push_back(run);
    out.t_ms.push_back(-1.0);
  }
  if (dim == 0) bad(path, line_no + 1, 1, "no dimension line");
}

void read_csv(const std::string& path, std::ifstream& in, const std::vector<std::string>& want, Dataset& out) {
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header;
  std::vector<int> input_at;  // the field of each input column
  int label_at = -1, run_at = -1, time_at = -1;
  const std::string file = base_name(path);
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = host::trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> f = host::split_csv(t);
    if (header.empty()) {
      header = f;
      std::vector<std::string> cols;
      for (std::size_t c = 0; c < f.size(); ++c) {
        if (f[c].empty()) bad(path, line_no, c + 1, "empty column name");
        if (std::count(f.begin(), f.end(), f[c]) > 1) bad(path, line_no, c + 1, "column '" + f[c] + "' twice");
        if (f[c] == "label") {
          label_at = static_cast<int>(c);
        } else if (f[c] == "run") {
          run_at = static_cast<int>(c);
        } else if (f[c] == "t_ms") {
          time_at = static_cast<int>(c);
        }
      }
      for (int k = 0; k < 6; ++k) {
        if (std::find(f.begin(), f.end(), kWrench[k]) == f.end()) {
          bad(path, line_no, 1, std::string("no column '") + kWrench[k] + "' (the header needs fx,fy,fz,mx,my,mz)");
        }
      }
      if (want.empty()) {
        for (int k = 0; k < 6; ++k) cols.push_back(kWrench[k]);
        for (const auto& name : f) {
          if (name != "label" && name != "run" && name != "t_ms" && std::find(cols.begin(), cols.end(), name) == cols.end())
            cols.push_back(name);
        }
      } else {
        cols = want;
      }
      for (const auto& name : cols) {
        const auto it = std::find(f.begin(), f.end(), name);
        if (it == f.end()) bad(path, line_no, 1, "no column '" + name + "', an input of the map");
        input_at.push_back(static_cast<int>(it - f.begin()));
      }
      check_columns(path, cols, out);
      continue;
    }
    if (f.size() != header.size()) {
      bad(path, line_no, std::min(f.size(), header.size()) + 1,
          std::to_string(f.size()) + " columns, expected " + std::to_string(header.size()));
    }
    std::vector<double> x(input_at.size());
    for (std::size_t k = 0; k < input_at.size(); ++k) {
      const std::string& cell = f[input_at[k]];
      if (!parse_double(cell, x[k])) bad(path, line_no, input_at[k] + 1, "'" + cell + "' is not a number");
    }
    out.x.push_back(std::move(x));
    std::string label = label_at >= 0 ? f[label_at] : "";
    if (label_at >= 0 && label.size() > 15)
      bad(path, line_no, label_at + 1, "label '" + label + "' is longer than 15 characters");
    out.label.push_back(label);
    out.run.push_back(run_at >= 0 ? file + ":" + f[run_at] : file);
    double time_ms = -1.0;
    if (time_at >= 0 && (!parse_double(f[time_at], time_ms) || time_ms < 0)) {
      bad(path, line_no, time_at + 1, "'" + f[time_at] + "' is not a time in ms (>= 0)");
    }
    out.t_ms.push_back(time_ms);
  }
  if (header.empty()) bad(path, line_no + 1, 1, "no header line (fx,fy,fz,mx,my,mz[,label][,run])");
  if (label_at >= 0) out.has_labels = true;
}

}  // namespace

void read_data(const std::string& path, const std::vector<std::string>& want_columns, Dataset& out) {
  std::ifstream in(path);
  if (!in) throw CommandError(host::kExitBadInput, "cannot read " + path);
  if (ends_with(path, ".dat")) {
    read_dat(path, in, want_columns, out);
  } else {
    read_csv(path, in, want_columns, out);
  }
}

std::vector<double> sample_times(const Dataset& d, int sample_rate_hz) {
  std::vector<double> t(d.x.size(), 0.0);
  std::map<std::string, std::size_t> index;  // samples seen of each run
  const double period_ms = 1000.0 / std::max(1, sample_rate_hz);
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const std::size_t k = index[d.run[i]]++;
    t[i] = i < d.t_ms.size() && d.t_ms[i] >= 0 ? d.t_ms[i] : static_cast<double>(k) * period_ms;
  }
  return t;
}

const char* to_string(ScaleKind k) {
  switch (k) {
    case ScaleKind::kNone: return "none";
    case ScaleKind::kFullScale: return "fullscale";
    case ScaleKind::kZScore: return "zscore";
  }
  return "?";
}

namespace {
double thousandths(double v) { return std::round(v * 1000.0) / 1000.0; }
}  // namespace

InputScaling fit_scaling(ScaleKind kind, const Dataset& d, double force_full_scale_n, double torque_full_scale_nm) {
  const std::size_t n = d.columns.size();
  InputScaling s;
  s.centre.assign(n, 0.0);
  s.full_scale.assign(n, 1.0);
  if (kind == ScaleKind::kNone) return s;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string& c = d.columns[k];
    if (kind == ScaleKind::kFullScale) {
      if (c == "fx" || c == "fy" || c == "fz") {
        s.full_scale[k] = force_full_scale_n;
      } else if (c == "mx" || c == "my" || c == "mz") {
        s.full_scale[k] = torque_full_scale_nm;
      } else {
        double m = 0;
        for (const auto& x : d.x) m = std::max(m, std::fabs(x[k]));
        s.full_scale[k] = m > 0 ? m : 1.0;
      }
    } else {
      double sum = 0, sum2 = 0;
      for (const auto& x : d.x) sum += x[k];
      const double mean = d.x.empty() ? 0.0 : sum / static_cast<double>(d.x.size());
      for (const auto& x : d.x) sum2 += (x[k] - mean) * (x[k] - mean);
      const double sd = d.x.size() > 1 ? std::sqrt(sum2 / static_cast<double>(d.x.size() - 1)) : 0.0;
      s.centre[k] = mean;
      s.full_scale[k] = sd > 0 ? 4.0 * sd : 1.0;
    }
    s.centre[k] = thousandths(s.centre[k]);
    s.full_scale[k] = std::max(0.001, thousandths(s.full_scale[k]));
  }
  return s;
}

void to_components(const InputScaling& s, const std::vector<double>& x, som::Component* out, std::size_t& clipped) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double c = std::round(16384.0 * (x[k] - s.centre[k]) / s.full_scale[k]);
    if (c < som::kComponentMin || c > som::kComponentMax) ++clipped;
    out[k] = static_cast<som::Component>(
        std::clamp(c, static_cast<double>(som::kComponentMin), static_cast<double>(som::kComponentMax)));
  }
}

}  // namespace ftskill::somhost
