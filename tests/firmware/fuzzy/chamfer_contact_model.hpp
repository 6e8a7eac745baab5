// tests/firmware/fuzzy/chamfer_contact_model.hpp — a small quasi-static contact model of a square
// peg landing on a square hole with 45-degree chamfers (or none), to check the rules' signs.
//
// World frame: hole axis = z, z up (away from the hole), block top face at z = 0, hole half-width
// a = side/2 + clearance. The chamfer surface at Chebyshev distance d = max(|x|,|y|) from the axis,
// a <= d <= a + c, lies at z = -(c - (d - a)) with the 45-degree normal (-sign, 0, 1)/sqrt(2) of its
// face (pointing up and toward the axis); beyond a + c it is the flat top (normal +z); inside the
// hole there is nothing. The peg (side w, held rigidly in pose dx, dy, theta) is lowered; its
// bottom face, sampled on a grid, presses into the surfaces with a penalty normal force; each point
// slides straight down relative to the block, so Coulomb friction mu opposes the tangential part
// of that motion. The peg is lowered until the contact force's z component reaches fz_target.
// Returns the contact wrench ON THE PEG: force in world axes, moment about the TCP (the centre of
// the peg's bottom face) and, for comparison, about a sensor on the peg axis h_sensor above it.
#pragma once

#include <array>
#include <cmath>

namespace ftskill::fuzzy::contact {

struct Geometry {
  double side = 0.025;         // peg side, m (seed 000 §4.3: 25 mm)
  double clearance = 0.00005;  // per side, m (0.1 mm diametral)
  double chamfer = 0.005;      // chamfer width, m (seed: 45 degrees, 5 mm); 0 = chamferless
  double mu = 0.3;             // friction
  double h_sensor = 0.10;      // sensor origin above the TCP, m
  bool bottom = false;         // true: a flat floor just below the top (a peg bottomed out)
};

struct Wrench {
  std::array<double, 3> force{};      // N, on the peg
  std::array<double, 3> moment_tcp{};  // N m, about the TCP
  std::array<double, 3> moment_sensor{};
};

namespace detail {

constexpr int kGrid = 81;

// Contact force on one sample point at (x, y) of the bottom face at height z, per unit stiffness.
inline std::array<double, 3> point_force(const Geometry& g, double x, double y, double z) {
  const double a = g.side / 2 + g.clearance;
  const double d = std::fmax(std::fabs(x), std::fabs(y));
  double surface = 0;
  std::array<double, 3> n{0, 0, 1};
  if (g.bottom) {
    surface = 0;
  } else if (d < a) {
    return {0, 0, 0};  // over the hole
  } else if (d < a + g.chamfer) {
    surface = -(g.chamfer - (d - a));
    const double s = 1.0 / std::sqrt(2.0);
    if (std::fabs(x) >= std::fabs(y)) {
      n = {-(x > 0 ? 1.0 : -1.0) * s, 0, s};
    } else {
      n = {0, -(y > 0 ? 1.0 : -1.0) * s, s};
    }
  }
  const double pen = surface - z;
  if (pen <= 0) return {0, 0, 0};
  // Relative motion of the peg point: straight down, v = (0, 0, -1). Tangential part t = v - (v.n)n.
  const double vn = -n[2];
  std::array<double, 3> t{-vn * n[0], -vn * n[1], -1 - vn * n[2]};
  const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  std::array<double, 3> f{pen * n[0], pen * n[1], pen * n[2]};
  if (tl > 1e-12) {
    for (int i = 0; i < 3; ++i) f[static_cast<std::size_t>(i)] -= g.mu * pen * t[static_cast<std::size_t>(i)] / tl;
  }
  return f;
}

inline Wrench wrench_at(const Geometry& g, double dx, double dy, double theta, double z, double k) {
  Wrench w;
  const double c = std::cos(theta), s = std::sin(theta);
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      // Point in the peg frame (relative to the TCP), then in the world.
      const double u = g.side * (static_cast<double>(i) / (kGrid - 1) - 0.5);
      const double v = g.side * (static_cast<double>(j) / (kGrid - 1) - 0.5);
      const double rx = c * u - s * v, ry = s * u + c * v;
      std::array<double, 3> f = point_force(g, dx + rx, dy + ry, z);
      for (double& fi : f) fi *= k;
      // Moment about the TCP: r x f with r = (rx, ry, 0); about the sensor r = (rx, ry, -h).
      const std::array<double, 3> m{ry * f[2], -rx * f[2], rx * f[1] - ry * f[0]};
      const double h = g.h_sensor;
      const std::array<double, 3> ms{ry * f[2] + h * f[1], -h * f[0] - rx * f[2], rx * f[1] - ry * f[0]};
      for (std::size_t a = 0; a < 3; ++a) {
        w.force[a] += f[a];
        w.moment_tcp[a] += m[a];
        w.moment_sensor[a] += ms[a];
      }
    }
  }
  return w;
}

}  // namespace detail

// The settled wrench when the peg at (dx, dy, theta) relative to the hole has been lowered until
// Fz = fz_target (bisection on the height). All zero if the peg enters the hole without contact
// (then the caller sees free space).
inline Wrench settle(const Geometry& g, double dx, double dy, double theta, double fz_target) {
  constexpr double kStiffness = 1e4;  // N/m per sample point: only the shape of the answer matters
  double hi = 0.001, lo = -0.02;      // heights of the peg bottom, m
  if (detail::wrench_at(g, dx, dy, theta, lo, kStiffness).force[2] < fz_target) return Wrench{};
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (hi + lo);
    if (detail::wrench_at(g, dx, dy, theta, mid, kStiffness).force[2] > fz_target) lo = mid; else hi = mid;
  }
  return detail::wrench_at(g, dx, dy, theta, 0.5 * (hi + lo), kStiffness);
}

}  // namespace ftskill::fuzzy::contact
