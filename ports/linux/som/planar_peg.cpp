// ports/linux/som/planar_peg.cpp — the planar peg's contact states and their wrenches.
#include "som/planar_peg.hpp"

#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace ftskill::somhost {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTouch = 1e-6;  // mm: a contact's features touch within this

struct V2 {
  double x = 0, y = 0;
};
V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.y + b.y}; }
V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.y - b.y}; }
V2 operator*(double k, V2 a) { return {k * a.x, k * a.y}; }
double dot(V2 a, V2 b) { return a.x * b.x + a.y * b.y; }

// The peg at a pose: its axes and corners.
struct Peg {
  V2 p, ex, ez, bl, br, tl, tr, sensor;
  double a, length;
  Peg(const PlanarPegGeometry& g, double x, double y, double angle_deg) {
    const double t = angle_deg * kPi / 180.0;
    a = g.peg_width_mm / 2;
    length = g.peg_length_mm;
    p = {x, y};
    ex = {std::cos(t), std::sin(t)};
    ez = {-std::sin(t), std::cos(t)};
    bl = p - a * ex;
    br = p + a * ex;
    tl = bl + length * ez;
    tr = br + length * ez;
    sensor = p + length * ez;
  }
  // Strictly inside, by more than tol.
  bool contains(V2 q, double tol) const {
    const double u = dot(q - p, ex), v = dot(q - p, ez);
    return u > -a + tol && u < a - tol && v > tol && v < length - tol;
  }
};

struct Hole {
  double b, depth;
  explicit Hole(const PlanarPegGeometry& g) : b((g.peg_width_mm + g.clearance_mm) / 2), depth(g.hole_depth_mm) {}
  V2 left_edge() const { return {-b, 0}; }
  V2 right_edge() const { return {b, 0}; }
  // Inside the part's solid (the block around the hole) by more than tol.
  bool solid(V2 q, double tol) const {
    return (q.y < -tol && (q.x < -b - tol || q.x > b + tol)) || q.y < -depth - tol;
  }
};

// Nothing of the peg inside the part and no corner of the part inside the peg.
bool clear(const Peg& peg, const Hole& hole) {
  if (peg.contains(hole.left_edge(), kTouch) || peg.contains(hole.right_edge(), kTouch)) return false;
  const V2 outline[5] = {peg.bl, peg.br, peg.tr, peg.tl, peg.bl};
  constexpr int kPointsAnEdge = 400;
  for (int e = 0; e < 4; ++e) {
    for (int k = 0; k <= kPointsAnEdge; ++k) {
      const V2 q = outline[e] + (static_cast<double>(k) / kPointsAnEdge) * (outline[e + 1] - outline[e]);
      if (hole.solid(q, kTouch)) return false;
    }
  }
  return true;
}

struct Contact {
  V2 point, normal;  // world; the normal pushes the peg
};

// The contacts of the (unmirrored) state at the pose, when its features touch; empty otherwise.
std::vector<Contact> contacts(int state, const Peg& peg, const Hole& hole) {
  const V2 up{0, 1}, across{1, 0};
  const V2 el = hole.left_edge(), er = hole.right_edge();
  const auto on_bottom_face = [&](V2 q, double lo, double hi) {
    const double u = dot(q - peg.p, peg.ex);
    return std::fabs(dot(q - peg.p, peg.ez)) < kTouch && u > lo && u < hi;
  };
  const auto on_right_side = [&](V2 q) {
    const double s = dot(q - peg.br, peg.ez);
    return std::fabs(dot(q - peg.br, peg.ex)) < kTouch && s > 0 && s < peg.length;
  };
  const bool bl_on_left_wall =
      std::fabs(peg.bl.x + hole.b) < kTouch && peg.bl.y < 0 && peg.bl.y > -hole.depth;
  switch (state) {
    case 1:
      if (on_bottom_face(el, -peg.a, 0)) return {{el, peg.ez}};
      break;
    case 2:
      if (bl_on_left_wall) return {{peg.bl, across}};
      break;
    case 3:
      if (std::fabs(peg.bl.y + hole.depth) < kTouch && peg.bl.x > -hole.b && peg.bl.x < hole.b) return {{peg.bl, up}};
      break;
    case 4:
      if (std::fabs(peg.br.y) < kTouch && peg.br.x > hole.b) return {{peg.br, up}};
      break;
    case 5:
      if (on_right_side(er)) return {{er, -1.0 * peg.ex}};
      break;
    case 6:
      if (bl_on_left_wall && on_right_side(er)) return {{peg.bl, across}, {er, -1.0 * peg.ex}};
      break;
    default:
      break;
  }
  return {};
}

// The unmirrored state at the pose: valid or not, and the wrench of the forces.
PlanarCheck unmirrored(int state, const PlanarPegGeometry& g, double x, double y, double angle_deg,
                       const std::array<double, 2>& force_n) {
  PlanarCheck r;
  const Peg peg(g, x, y, angle_deg);
  const Hole hole(g);
  if (std::fabs(angle_deg) > g.max_angle_deg + 1e-9) return r;
  const std::vector<Contact> cs = contacts(state, peg, hole);
  if (cs.empty() || !clear(peg, hole)) return r;
  r.valid = true;
  r.wrench.angle_deg = angle_deg;
  r.wrench.x_mm = x;
  r.wrench.y_mm = y;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const V2 f = force_n[i] * cs[i].normal;
    const double fx = dot(f, peg.ex), fz = dot(f, peg.ez);
    const V2 arm = cs[i].point - peg.sensor;
    const double rx = dot(arm, peg.ex) / 1000.0, rz = dot(arm, peg.ez) / 1000.0;  // m
    r.wrench.fx += fx;
    r.wrench.fz += fz;
    r.wrench.my += rz * fx - rx * fz;
  }
  return r;
}

PlanarSample mirror(PlanarSample s) {
  s.fx = -s.fx;
  s.my = -s.my;
  s.angle_deg = s.angle_deg == 0 ? 0.0 : -s.angle_deg;
  s.x_mm = s.x_mm == 0 ? 0.0 : -s.x_mm;
  return s;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

std::string PlanarState::name() const { return "p" + std::to_string(number) + (mirrored ? "'" : ""); }

std::optional<PlanarState> parse_planar_state(const std::string& s) {
  if (s.size() < 2 || s.size() > 3 || s[0] != 'p' || s[1] < '1' || s[1] > '0' + kPlanarStateCount) return std::nullopt;
  if (s.size() == 3 && s[2] != '\'') return std::nullopt;
  return PlanarState{s[1] - '0', s.size() == 3};
}

PlanarCheck planar_wrench(const PlanarState& state, const PlanarPegGeometry& g, double x_mm, double y_mm,
                          double angle_deg, const std::array<double, 2>& force_n) {
  if (!state.mirrored) return unmirrored(state.number, g, x_mm, y_mm, angle_deg, force_n);
  PlanarCheck r = unmirrored(state.number, g, -x_mm, y_mm, -angle_deg, force_n);
  r.wrench = mirror(r.wrench);
  return r;
}

PlanarSample sample_planar_state(const PlanarState& state, const PlanarPegGeometry& g, std::mt19937_64& rng) {
  const Hole hole(g);
  const double a = g.peg_width_mm / 2;
  const double amax = g.max_angle_deg;
  constexpr int kTries = 20000;
  for (int attempt = 0; attempt < kTries; ++attempt) {
    // A pose that puts the state's features in touch (unmirrored), then the check.
    double theta = uniform(rng, -amax, amax);
    V2 p{};
    const auto axes = [&](double t) {
      const double r = t * kPi / 180.0;
      return std::pair<V2, V2>{{std::cos(r), std::sin(r)}, {-std::sin(r), std::cos(r)}};
    };
    auto [ex, ez] = axes(theta);
    switch (state.number) {
      case 1:  // the left edge on the bottom face at u in (-a, 0)
        p = hole.left_edge() + uniform(rng, 0, a) * ex;
        break;
      case 2:  // the bottom-left corner on the left wall at depth d
        p = V2{-hole.b, -uniform(rng, 0, hole.depth)} + a * ex;
        break;
      case 3:  // the bottom-left corner on the hole's bottom
        p = V2{uniform(rng, -hole.b, hole.b), -hole.depth} + a * ex;
        break;
      case 4:  // the bottom-right corner on the top surface, right of the hole
        p = V2{hole.b + uniform(rng, 0, 2 * a), 0} - a * ex;
        break;
      case 5:  // the right edge on the right side at s in (0, L)
        p = hole.right_edge() - a * ex - uniform(rng, 0, g.peg_length_mm) * ez;
        break;
      case 6: {  // the bottom-left corner on the left wall and the right edge on the right side:
                 // 2b cos + d sin = 2a
        const double d = uniform(rng, 0, hole.depth);
        const double r = std::hypot(2 * hole.b, d), phi = std::atan2(d, 2 * hole.b);
        if (2 * a > r) continue;
        const double root = std::acos(2 * a / r);
        theta = (phi + (attempt % 2 == 0 ? -root : root)) * 180.0 / kPi;
        std::tie(ex, ez) = axes(theta);
        p = V2{-hole.b, -d} + a * ex;
        break;
      }
      default:
        throw std::runtime_error("planar peg: no state p" + std::to_string(state.number));
    }
    const std::array<double, 2> f{uniform(rng, g.min_force_n, g.max_force_n), uniform(rng, g.min_force_n, g.max_force_n)};
    const PlanarCheck c = unmirrored(state.number, g, p.x, p.y, theta, f);
    if (!c.valid) continue;
    PlanarSample s = c.wrench;
    std::normal_distribution<double> force_noise(0.0, g.noise_n), moment_noise(0.0, g.noise_nm);
    if (g.noise_n > 0) {
      s.fx += force_noise(rng);
      s.fz += force_noise(rng);
    }
    if (g.noise_nm > 0) s.my += moment_noise(rng);
    return state.mirrored ? mirror(s) : s;
  }
  throw std::runtime_error("planar peg: no configuration of " + state.name() + " found in this geometry");
}

}  // namespace ftskill::somhost
