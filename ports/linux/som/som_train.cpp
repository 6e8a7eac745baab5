// ports/linux/som/som_train.cpp — initial weights, the two training phases on the firmware's map,
// and the figures' building blocks (best and second-best unit, lattice adjacency).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "som/som_host.hpp"

namespace ftskill::somhost {

namespace {

// Uniform in [0, n), the same on every platform (mt19937's output is fixed by the standard).
std::uint32_t below(std::mt19937& rng, std::uint32_t n) {
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(rng()) * n) >> 32);
}

som::Component clip(double v) {
  return static_cast<som::Component>(
      std::clamp(std::round(v), static_cast<double>(som::kComponentMin), static_cast<double>(som::kComponentMax)));
}

// The largest eigenvalue and its eigenvector of a symmetric n x n matrix, by power iteration.
void power_iteration(const std::vector<double>& a, int n, std::vector<double>& v, double& lambda) {
  v.assign(n, 0.0);
  for (int k = 0; k < n; ++k) v[k] = 1.0 / std::sqrt(static_cast<double>(n)) * (1.0 + 0.1 * k);
  lambda = 0;
  for (int it = 0; it < 500; ++it) {
    std::vector<double> w(n, 0.0);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) w[r] += a[r * n + c] * v[c];
    double norm = 0;
    for (double x : w) norm += x * x;
    norm = std::sqrt(norm);
    if (norm == 0) return;
    for (int k = 0; k < n; ++k) v[k] = w[k] / norm;
    lambda = norm;
  }
}

}  // namespace

void initialise(FirmwareMap& map, InitKind kind, const std::vector<std::vector<som::Component>>& data,
                std::uint32_t seed) {
  const int n = map.inputs();
  const int units = map.units();
  if (kind == InitKind::kRandom) {
    std::vector<int> lo(n, som::kComponentMax), hi(n, som::kComponentMin);
    for (const auto& x : data)
      for (int k = 0; k < n; ++k) {
        lo[k] = std::min<int>(lo[k], x[k]);
        hi[k] = std::max<int>(hi[k], x[k]);
      }
    std::mt19937 rng(seed);
    for (int i = 0; i < units; ++i) {
      FirmwareMap::Input w{};
      for (int k = 0; k < n; ++k) {
        w[k] = hi[k] < lo[k] ? som::Component{0}
                             : static_cast<som::Component>(
                                   lo[k] + static_cast<int>(below(rng, static_cast<std::uint32_t>(hi[k] - lo[k] + 1))));
      }
      (void)map.set_weights(static_cast<som::UnitIndex>(i), w);
    }
    return;
  }
  // Linear: the mean plus the two principal axes, each spanning +-sqrt(eigenvalue) across the map
  // (width along the first, height along the second), as SOM_PAK's lininit.
  std::vector<double> mean(n, 0.0), cov(static_cast<std::size_t>(n) * n, 0.0);
  for (const auto& x : data)
    for (int k = 0; k < n; ++k) mean[k] += x[k];
  for (double& m : mean) m /= std::max<std::size_t>(1, data.size());
  for (const auto& x : data)
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) cov[r * n + c] += (x[r] - mean[r]) * (x[c] - mean[c]);
  for (double& c : cov) c /= std::max<std::size_t>(1, data.size());
  std::vector<double> e1, e2;
  double l1 = 0, l2 = 0;
  power_iteration(cov, n, e1, l1);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) cov[r * n + c] -= l1 * e1[r] * e1[c];
  power_iteration(cov, n, e2, l2);
  const int w = map.shape().width, h = map.shape().height;
  for (int i = 0; i < units; ++i) {
    const double u = w > 1 ? 2.0 * (i % w) / (w - 1) - 1.0 : 0.0;
    const double v = h > 1 ? 2.0 * (i / w) / (h - 1) - 1.0 : 0.0;
    FirmwareMap::Input x{};
    for (int k = 0; k < n; ++k)
      x[k] = clip(mean[k] + u * std::sqrt(std::max(0.0, l1)) * e1[k] + v * std::sqrt(std::max(0.0, l2)) * e2[k]);
    (void)map.set_weights(static_cast<som::UnitIndex>(i), x);
  }
}

double train(FirmwareMap& map, const TrainSettings& s, const std::vector<std::vector<som::Component>>& data) {
  std::mt19937 rng(s.seed ^ 0x9E3779B9u);
  std::vector<std::uint32_t> order(data.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::size_t pos = order.size();
  const auto shuffle = [&] {
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[below(rng, static_cast<std::uint32_t>(i))]);
    pos = 0;
  };
  // The samples as the map's Input rows, once.
  std::vector<FirmwareMap::Input> rows(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    for (int k = 0; k < kMaxInputs; ++k) rows[i][k] = k < map.inputs() ? data[i][k] : som::Component{0};
  }
  const std::uint64_t total = static_cast<std::uint64_t>(s.order.steps) + s.tune.steps;
  std::uint64_t done = 0;
  int shown = -1;
  double seconds = 0;
  for (const Phase& p : {s.order, s.tune}) {
    if (p.steps == 0) continue;
    som::TrainingConfig c;
    c.enabled = true;
    c.neighbourhood = s.neighbourhood;
    c.steps = p.steps;
    c.alpha = static_cast<Unorm>(std::lround(p.alpha * 32768.0));
    c.radius_q16 = static_cast<std::uint32_t>(std::lround(p.radius * 65536.0));
    c.units_per_call = 0xFFFF;
    (void)map.configure_training(c);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint32_t t = 0; t < p.steps; ++t) {
      if (pos == order.size()) shuffle();
      (void)map.train(rows[order[pos++]]);
      if (s.progress) {
        ++done;
        const int pct = static_cast<int>(done * 100 / total);
        if (pct != shown) {
          shown = pct;
          char bar[51];
          for (int b = 0; b < 50; ++b) bar[b] = b < pct / 2 ? '#' : '.';
          bar[50] = '\0';
          std::fprintf(stderr, "\rtraining [%s] %3d%%", bar, pct);
        }
      }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  if (s.progress) std::fprintf(stderr, "\n");
  return seconds;
}

Winners winners(const FirmwareMap& map, const som::Component* x) {
  Winners r;
  FirmwareMap::Input in{};
  for (int k = 0; k < map.inputs(); ++k) in[k] = x[k];
  r.best = map.best_match(in);
  som::SquaredDistance second = ~som::SquaredDistance{0};
  for (int i = 0; i < map.units(); ++i) {
    if (i == r.best.unit) continue;
    som::SquaredDistance d = 0;
    (void)map.squared_distance(in, static_cast<som::UnitIndex>(i), d);
    if (d < second) {
      second = d;
      r.second = i;
    }
  }
  return r;
}

bool adjacent(const FirmwareMap& map, int a, int b) {
  const int w = map.shape().width;
  return som::lattice_distance4(map.shape().topology, a % w, a / w, b % w, b / w) <= 4u;
}

double distance_full_scales(som::SquaredDistance d2) { return std::sqrt(static_cast<double>(d2)) / 16384.0; }

}  // namespace ftskill::somhost
