// tests/firmware/som/som_reference.hpp — a double-precision self-organizing map written from the
// SOM_PAK 3.1 manual's description of its algorithm (Kohonen, Hynninen, Kangas, Laaksonen 1996,
// §2 and the vsom program), used as the oracle of the integer firmware/som. It shares no code
// with it: double arithmetic, real square roots, the hexagonal distance as the manual's
// geometry (odd rows shifted half a unit right, rows sqrt(3)/2 apart), neighbourhoods and
// schedules as real-valued formulas. Host only (std::vector).
//
//   best match    c = argmin ||x - m_i||² (squared Euclidean), the first unit wins a tie
//   bubble        h_ci = alpha(t) if ||r_c - r_i|| <= radius(t), else 0
//   gaussian      h_ci = alpha(t) exp(-||r_c - r_i||² / (2 radius(t)²))
//   update        m_i := m_i + h_ci (x - m_i), every unit
//   schedule      alpha(t) = alpha(0) (L - t) / L,  radius(t) = 1 + (radius(0) - 1) (L - t) / L
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace ftskill::test {

class SomReference {
 public:
  SomReference(int xdim, int ydim, int dim, bool hexa, bool gaussian)
      : xdim_(xdim), ydim_(ydim), dim_(dim), hexa_(hexa), gaussian_(gaussian),
        codes_(static_cast<std::size_t>(xdim * ydim), std::vector<double>(static_cast<std::size_t>(dim), 0.0)) {}

  // Distance between two units on the lattice (the manual's rect and hexa geometry).
  double map_distance(int bx, int by, int tx, int ty) const {
    if (!hexa_) return std::sqrt(static_cast<double>((bx - tx) * (bx - tx) + (by - ty) * (by - ty)));
    const double pbx = bx + (by % 2 == 1 ? 0.5 : 0.0);
    const double ptx = tx + (ty % 2 == 1 ? 0.5 : 0.0);
    const double row = std::sqrt(3.0) / 2.0;
    const double dx = pbx - ptx;
    const double dy = (by - ty) * row;
    return std::sqrt(dx * dx + dy * dy);
  }

  double squared_distance(const std::vector<double>& x, std::size_t unit) const {
    double s = 0.0;
    for (int k = 0; k < dim_; ++k) {
      const double d = x[static_cast<std::size_t>(k)] - codes_[unit][static_cast<std::size_t>(k)];
      s += d * d;
    }
    return s;
  }

  std::size_t winner(const std::vector<double>& x, double* best_out = nullptr) const {
    std::size_t best = 0;
    double best_d = squared_distance(x, 0);
    for (std::size_t i = 1; i < codes_.size(); ++i) {
      const double d = squared_distance(x, i);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    if (best_out != nullptr) *best_out = best_d;
    return best;
  }

  static double alpha_at(double alpha0, long t, long length) {
    return alpha0 * static_cast<double>(length - t) / static_cast<double>(length);
  }
  static double radius_at(double radius0, long t, long length) {
    return 1.0 + (radius0 - 1.0) * static_cast<double>(length - t) / static_cast<double>(length);
  }

  static constexpr std::size_t kOwnWinner = static_cast<std::size_t>(-1);

  // Training step t of a schedule of `length` steps; returns the winner it used: its own, or
  // `forced` when given (the tests make it follow the integer map's choice at a near tie).
  std::size_t train(const std::vector<double>& x, long t, long length, double alpha0, double radius0,
                    std::size_t forced = kOwnWinner) {
    const double alpha = alpha_at(alpha0, t, length);
    const double radius = radius_at(radius0, t, length);
    const std::size_t c = forced == kOwnWinner ? winner(x) : forced;
    const int bx = static_cast<int>(c) % xdim_, by = static_cast<int>(c) / xdim_;
    for (std::size_t i = 0; i < codes_.size(); ++i) {
      const int tx = static_cast<int>(i) % xdim_, ty = static_cast<int>(i) / xdim_;
      const double dd = map_distance(bx, by, tx, ty);
      double h = 0.0;
      if (gaussian_) {
        h = alpha * std::exp(-dd * dd / (2.0 * radius * radius));
      } else if (dd <= radius) {
        h = alpha;
      }
      for (int k = 0; k < dim_; ++k) {
        double& m = codes_[i][static_cast<std::size_t>(k)];
        m += h * (x[static_cast<std::size_t>(k)] - m);
      }
    }
    return c;
  }

  std::vector<double>& code(std::size_t i) { return codes_[i]; }
  const std::vector<double>& code(std::size_t i) const { return codes_[i]; }
  std::size_t units() const { return codes_.size(); }

 private:
  int xdim_, ydim_, dim_;
  bool hexa_, gaussian_;
  std::vector<std::vector<double>> codes_;
};

}  // namespace ftskill::test
