// tests/firmware/artmap/test_data.hpp — data for the ARTMAP tests: a deterministic generator,
// the circle-in-the-square benchmark (Carpenter et al. 1992) and a CSV reader for the Wisconsin
// breast-cancer set that python3-sklearn installs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/unorm.hpp"

namespace ftskill::test {

// 32-bit linear congruential generator (Numerical Recipes constants): the same sequence on every
// platform, unlike std:: distributions.
class Lcg {
 public:
  explicit Lcg(std::uint32_t seed) : state_(seed * 2654435761u + 12345u) {}
  std::uint32_t next() {
    state_ = state_ * 1664525u + 1013904223u;
    return state_;
  }
  // Uniform in [0, n), from the high bits.
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>((static_cast<std::uint64_t>(next()) * n) >> 32); }
  double uniform() { return (next() >> 8) / 16777216.0; }

 private:
  std::uint32_t state_;
};

template <int D>
std::vector<double> to_doubles(const Unorm (&x)[D]) {
  std::vector<double> v(D);
  for (int i = 0; i < D; ++i) v[i] = x[i] / 32768.0;
  return v;
}

struct Sample {
  std::vector<Unorm> x;
  int label = 0;
};

// Circle of area 1/2 centred in the unit square: label 1 inside, 0 outside.
inline int circle_label(double x, double y) {
  const double r2 = 1.0 / (2.0 * 3.14159265358979323846);
  return (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) < r2 ? 1 : 0;
}

inline std::vector<Sample> circle_training_set(std::size_t n, std::uint32_t seed) {
  Lcg rng(seed);
  std::vector<Sample> out(n);
  for (auto& s : out) {
    const double x = rng.uniform(), y = rng.uniform();
    s.x = {unorm_from_float(static_cast<float>(x)), unorm_from_float(static_cast<float>(y))};
    s.label = circle_label(s.x[0] / 32768.0, s.x[1] / 32768.0);
  }
  return out;
}

// A grid of side x side cell centres over the square.
inline std::vector<Sample> circle_test_grid(int side) {
  std::vector<Sample> out;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      Sample s;
      s.x = {unorm_from_float(static_cast<float>((i + 0.5) / side)), unorm_from_float(static_cast<float>((j + 0.5) / side))};
      s.label = circle_label(s.x[0] / 32768.0, s.x[1] / 32768.0);
      out.push_back(s);
    }
  }
  return out;
}

// sklearn's breast_cancer.csv: a header "569,30,malignant,benign", then 30 features and the
// target (0 malignant, 1 benign). Features are min-max normalised over the whole set to [0, 1].
inline std::vector<Sample> read_breast_cancer(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (install python3-sklearn)");
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  std::vector<int> labels;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> row;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    labels.push_back(static_cast<int>(row.back()));
    row.pop_back();
    rows.push_back(row);
  }
  const std::size_t m = rows.empty() ? 0 : rows[0].size();
  std::vector<double> lo(m, 1e300), hi(m, -1e300);
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < m; ++i) {
      lo[i] = std::min(lo[i], r[i]);
      hi[i] = std::max(hi[i], r[i]);
    }
  }
  std::vector<Sample> out(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    out[k].label = labels[k];
    for (std::size_t i = 0; i < m; ++i) {
      const double v = hi[i] > lo[i] ? (rows[k][i] - lo[i]) / (hi[i] - lo[i]) : 0.0;
      out[k].x.push_back(unorm_from_float(static_cast<float>(v)));
    }
  }
  return out;
}

}  // namespace ftskill::test
