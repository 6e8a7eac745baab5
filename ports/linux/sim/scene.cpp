// ports/linux/sim/scene.cpp — MJCF generation for the peg-in-hole cell (see scene.hpp).
#include "sim/scene.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ftskill::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMm = 1e-3;
constexpr double kWallThickness = 15e-3;   // radial thickness of the hole's material boxes
constexpr double kWedgeThickness = 4e-3;   // thickness of a chamfer wedge behind its plane
constexpr double kOverlap = 0.3e-3;        // extra tangential length of every box (safe: see scene.hpp)
constexpr double kCarriageMass = 0.5;      // kg, each of the x, y, z carriages
constexpr double kWristMass = 0.2;         // kg, the wrist flange and sensor body
constexpr double kRotorArmature = 1e-3;    // kg m^2 on the hinges: keeps the servo mode < 600 rad/s

// One facet of the convex hole: outward normal angle (towards the material) and distance of its
// plane from the hole axis.
struct Facet {
  double angle;
  double distance;
};

void require(bool ok, const std::string& name, double value, const std::string& rule) {
  if (!ok) {
    std::ostringstream s;
    s << name << " = " << value << ": " << rule;
    throw std::invalid_argument(s.str());
  }
}

std::vector<Facet> hole_facets(const SceneParams& p) {
  const double half = 0.5 * p.peg_size_mm * kMm + 0.5 * p.clearance_mm * kMm;  // peg half size + gap a side
  std::vector<Facet> f;
  switch (p.peg) {
    case PegShape::kSquare:
      for (int i = 0; i < 4; ++i) f.push_back({i * kPi / 2.0, half});
      break;
    case PegShape::kCircle:
      for (int i = 0; i < p.circle_facets; ++i) f.push_back({2.0 * kPi * i / p.circle_facets, half});
      break;
    case PegShape::kRadiusedSquare: {
      // Straight sides at +-half; the (+x,+y) corner is an arc of radius R + gap about (h-R, h-R),
      // approximated by facets tangent to it (circumscribed, so the peg never interferes).
      const double h = 0.5 * p.peg_size_mm * kMm;
      const double r = p.corner_radius_mm * kMm;
      const double centre = h - r;
      const double arc_radius = r + 0.5 * p.clearance_mm * kMm;
      const int m = p.circle_facets / 4;
      f.push_back({0.0, half});
      for (int k = 0; k < m; ++k) {
        const double a = (k + 0.5) * (kPi / 2.0) / m;
        f.push_back({a, arc_radius + centre * (std::cos(a) + std::sin(a))});
      }
      f.push_back({kPi / 2.0, half});
      f.push_back({kPi, half});
      f.push_back({3.0 * kPi / 2.0, half});
      break;
    }
  }
  return f;
}

// Intersection of facet lines a and b (n.p = d each), in the plane.
void intersect(const Facet& a, const Facet& b, double& x, double& y) {
  const double a1 = std::cos(a.angle), b1 = std::sin(a.angle);
  const double a2 = std::cos(b.angle), b2 = std::sin(b.angle);
  const double det = a1 * b2 - a2 * b1;
  x = (a.distance * b2 - b.distance * b1) / det;
  y = (a1 * b.distance - a2 * a.distance) / det;
}

void add_box(std::vector<HoleBox>& out, const std::string& name, const double c[3], const double x_axis[3],
             const double y_axis[3], const double half[3]) {
  HoleBox b;
  b.name = name;
  for (int i = 0; i < 3; ++i) {
    b.centre[i] = c[i];
    b.half[i] = half[i];
  }
  const double z_axis[3] = {x_axis[1] * y_axis[2] - x_axis[2] * y_axis[1], x_axis[2] * y_axis[0] - x_axis[0] * y_axis[2],
                            x_axis[0] * y_axis[1] - x_axis[1] * y_axis[0]};
  for (int r = 0; r < 3; ++r) {  // row-major, the columns are the box's axes
    b.rotation[3 * r + 0] = x_axis[r];
    b.rotation[3 * r + 1] = y_axis[r];
    b.rotation[3 * r + 2] = z_axis[r];
  }
  out.push_back(b);
}

void write_box_geom(std::ostringstream& s, const HoleBox& b) {
  const double* r = b.rotation;
  s << "    <geom name=\"" << b.name << "\" type=\"box\" pos=\"" << b.centre[0] << ' ' << b.centre[1] << ' '
    << b.centre[2] << "\" xyaxes=\"" << r[0] << ' ' << r[3] << ' ' << r[6] << ' ' << r[1] << ' ' << r[4] << ' '
    << r[7] << "\" size=\"" << b.half[0] << ' ' << b.half[1] << ' ' << b.half[2] << "\" rgba=\"0.6 0.6 0.65 1\"/>\n";
}

std::vector<HoleBox> make_hole_boxes(const SceneParams& p) {
  std::vector<HoleBox> s;
  const std::vector<Facet> f = hole_facets(p);
  const std::size_t n = f.size();
  const double c = p.chamfer_mm * kMm;
  const double depth = p.hole_depth_mm * kMm;
  for (std::size_t i = 0; i < n; ++i) {
    const Facet& prev = f[(i + n - 1) % n];
    const Facet& next = f[(i + 1) % n];
    double x0, y0, x1, y1;
    intersect(prev, f[i], x0, y0);
    intersect(f[i], next, x1, y1);
    const double nx = std::cos(f[i].angle), ny = std::sin(f[i].angle);
    const double tx = -ny, ty = nx;
    const double t0 = x0 * tx + y0 * ty, t1 = x1 * tx + y1 * ty;
    // The offset (top) polygon's segment grows by c * tan(turn / 2) at each end.
    auto turn = [](double a, double b) {
      double d = b - a;
      while (d < 0) d += 2.0 * kPi;
      while (d >= 2.0 * kPi) d -= 2.0 * kPi;
      return d;
    };
    const double grow0 = c * std::tan(0.5 * turn(prev.angle, f[i].angle));
    const double grow1 = c * std::tan(0.5 * turn(f[i].angle, next.angle));
    const double tc = 0.5 * (t0 + t1) + 0.5 * (grow1 - grow0);
    const double th = 0.5 * (t1 - t0) + 0.5 * (grow0 + grow1) + kOverlap;
    const double d = f[i].distance;
    const double n3[3] = {nx, ny, 0}, t3[3] = {tx, ty, 0};
    const std::string tag = std::to_string(i);
    {  // wall below the chamfer
      const double r = d + 0.5 * kWallThickness;
      const double ctr[3] = {nx * r + tx * tc, ny * r + ty * tc, -0.5 * (depth + c)};
      const double half[3] = {0.5 * kWallThickness, th, 0.5 * (depth - c)};
      add_box(s, "wall" + tag, ctr, n3, t3, half);
    }
    if (c > 0) {
      {  // top surface behind the chamfer
        const double r = d + c + 0.5 * kWallThickness;
        const double ctr[3] = {nx * r + tx * tc, ny * r + ty * tc, -0.5 * c};
        const double half[3] = {0.5 * kWallThickness, th, 0.5 * c};
        add_box(s, "top" + tag, ctr, n3, t3, half);
      }
      {  // 45-degree wedge: its face is the chamfer, its body behind it
        const double s2 = std::sqrt(0.5);
        const double a3[3] = {nx * s2, ny * s2, s2};     // up the slope
        const double b3[3] = {nx * s2, ny * s2, -s2};    // into the material
        const double mid_r = d + 0.5 * c;
        const double ctr[3] = {nx * mid_r + tx * tc + b3[0] * 0.5 * kWedgeThickness,
                               ny * mid_r + ty * tc + b3[1] * 0.5 * kWedgeThickness,
                               -0.5 * c + b3[2] * 0.5 * kWedgeThickness};
        const double half[3] = {c * s2, th, 0.5 * kWedgeThickness};
        add_box(s, "chamfer" + tag, ctr, a3, t3, half);
      }
    }
  }
  // Floor of the hole.
  const double ctr[3] = {0, 0, -depth - 0.005};
  const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
  const double big = 0.5 * p.peg_size_mm * kMm + c + kWallThickness;
  const double half[3] = {big, big, 0.005};
  add_box(s, "floor", ctr, ex, ey, half);
  return s;
}

double peg_area_m2(const SceneParams& p) {
  const double a = p.peg_size_mm * kMm;
  const double r = p.corner_radius_mm * kMm;
  switch (p.peg) {
    case PegShape::kSquare: return a * a;
    case PegShape::kCircle: return kPi * 0.25 * a * a;
    case PegShape::kRadiusedSquare: return a * a - (r * r - 0.25 * kPi * r * r);
  }
  return a * a;
}

void write_peg(std::ostringstream& s, const SceneParams& p) {
  const double h = 0.5 * p.peg_size_mm * kMm;
  const double half_l = 0.5 * p.peg_length_mm * kMm;
  const double m = peg_mass_kg(p);
  // Explicit inertial: overlapping geoms of a composite peg would double-count mass.
  const double ixx = m * ((2 * h) * (2 * h) + (2 * half_l) * (2 * half_l)) / 12.0;
  const double izz = m * (2 * h) * (2 * h) / 6.0;
  s << "            <inertial pos=\"0 0 " << -half_l << "\" mass=\"" << m << "\" diaginertia=\"" << ixx << ' '
    << ixx << ' ' << izz << "\"/>\n";
  const char* common = " rgba=\"0.8 0.5 0.2 1\"";
  switch (p.peg) {
    case PegShape::kSquare:
      s << "            <geom name=\"peg\" type=\"box\" pos=\"0 0 " << -half_l << "\" size=\"" << h << ' ' << h
        << ' ' << half_l << "\"" << common << "/>\n";
      break;
    case PegShape::kCircle:
      s << "            <geom name=\"peg\" type=\"cylinder\" pos=\"0 0 " << -half_l << "\" size=\"" << h << ' '
        << half_l << "\"" << common << "/>\n";
      break;
    case PegShape::kRadiusedSquare: {
      const double r = p.corner_radius_mm * kMm;
      const double k = h - r;  // the rounded corner's centre, on the diagonal
      // Union of two boxes and a cylinder is exactly the square with its (+x,+y) corner rounded.
      s << "            <geom name=\"peg_a\" type=\"box\" pos=\"0 " << 0.5 * (k - h) << ' ' << -half_l
        << "\" size=\"" << h << ' ' << 0.5 * (h + k) << ' ' << half_l << "\"" << common << "/>\n";
      s << "            <geom name=\"peg_b\" type=\"box\" pos=\"" << 0.5 * (k - h) << " 0 " << -half_l
        << "\" size=\"" << 0.5 * (h + k) << ' ' << h << ' ' << half_l << "\"" << common << "/>\n";
      s << "            <geom name=\"peg_c\" type=\"cylinder\" pos=\"" << k << ' ' << k << ' ' << -half_l
        << "\" size=\"" << r << ' ' << half_l << "\"" << common << "/>\n";
      break;
    }
  }
  s << "            <site name=\"ft\" pos=\"0 0 0\" size=\"0.002\"/>\n";
}

}  // namespace

bool hole_as_one_geom(const SceneParams& p) { return !p.hole_box_geoms; }

std::vector<HoleBox> hole_boxes(const SceneParams& p) {
  p.validate();
  return make_hole_boxes(p);
}

PegShape parse_peg_shape(const std::string& name) {
  if (name == "square") return PegShape::kSquare;
  if (name == "circle") return PegShape::kCircle;
  if (name == "radiused-square") return PegShape::kRadiusedSquare;
  throw std::invalid_argument("peg '" + name + "': must be square, circle or radiused-square");
}

const char* to_string(PegShape shape) {
  switch (shape) {
    case PegShape::kSquare: return "square";
    case PegShape::kCircle: return "circle";
    case PegShape::kRadiusedSquare: return "radiused-square";
  }
  return "?";
}

void SceneParams::validate() const {
  require(peg_size_mm >= 5.0 && peg_size_mm <= 100.0, "peg_size_mm", peg_size_mm, "must be in [5, 100]");
  require(clearance_mm > 0.0 && clearance_mm < 5.0, "clearance_mm", clearance_mm, "must be > 0 and < 5");
  require(chamfer_mm >= 0.0 && chamfer_mm <= 20.0, "chamfer_mm", chamfer_mm, "must be in [0, 20] (0 = chamferless)");
  require(peg_length_mm >= 10.0 && peg_length_mm <= 200.0, "peg_length_mm", peg_length_mm, "must be in [10, 200]");
  require(hole_depth_mm > three_quarter_depth_mm() && hole_depth_mm <= 300.0, "hole_depth_mm", hole_depth_mm,
          "must exceed three-quarter peg length (" + std::to_string(three_quarter_depth_mm()) + " mm) and be <= 300");
  require(hole_depth_mm > chamfer_mm, "hole_depth_mm", hole_depth_mm, "must exceed the chamfer width");
  require(friction >= 0.0 && friction <= 2.0, "friction", friction, "must be in [0, 2]");
  require(circle_facets >= 8 && circle_facets <= 256 && circle_facets % 4 == 0, "circle_facets", circle_facets,
          "must be a multiple of 4 in [8, 256]");
  require(corner_radius_mm > 0.0 && corner_radius_mm <= 0.5 * peg_size_mm, "corner_radius_mm", corner_radius_mm,
          "must be > 0 and <= half the peg size");
  require(start_height_mm >= 0.0 && start_height_mm <= 100.0, "start_height_mm", start_height_mm, "must be in [0, 100]");
  require(density_kg_m3 > 0.0, "density_kg_m3", density_kg_m3, "must be > 0");
  require(k_translation_n_per_m >= 1e3 && k_translation_n_per_m <= 1e6, "k_translation_n_per_m",
          k_translation_n_per_m, "must be in [1e3, 1e6]");
  require(k_lateral_n_per_m == 0.0 || (k_lateral_n_per_m >= 1e2 && k_lateral_n_per_m <= 1e6), "k_lateral_n_per_m",
          k_lateral_n_per_m, "must be 0 (k_translation_n_per_m) or in [1e2, 1e6]");
  require(k_rz_nm_per_rad >= 1.0 && k_rz_nm_per_rad <= 1e3, "k_rz_nm_per_rad", k_rz_nm_per_rad, "must be in [1, 1e3]");
  require(k_tilt_nm_per_rad >= 1.0 && k_tilt_nm_per_rad <= 1e4, "k_tilt_nm_per_rad", k_tilt_nm_per_rad,
          "must be in [1, 1e4]");
  require(damping_ratio >= 0.2 && damping_ratio <= 5.0, "damping_ratio", damping_ratio, "must be in [0.2, 5]");
  require(timestep_s >= 1e-4 && timestep_s <= 2e-3, "timestep_s", timestep_s, "must be in [1e-4, 2e-3]");
}

double peg_mass_kg(const SceneParams& p) {
  return p.density_kg_m3 * peg_area_m2(p) * p.peg_length_mm * kMm;
}

std::string build_mjcf(const SceneParams& p) {
  p.validate();
  std::ostringstream s;
  s.precision(12);
  const double mpeg = peg_mass_kg(p);
  const double m_wrist_down = kWristMass + mpeg;
  const double m_z = kCarriageMass + m_wrist_down;
  const double m_y = kCarriageMass + m_z;
  const double m_x = kCarriageMass + m_y;
  const double kt = p.k_translation_n_per_m;
  const double kl = p.k_lateral_n_per_m > 0 ? p.k_lateral_n_per_m : kt;
  auto damping = [&](double k, double mass) { return p.damping_ratio * 2.0 * std::sqrt(k * mass); };
  const double h = 0.5 * p.peg_size_mm * kMm;
  const double izz_peg = mpeg * (2 * h) * (2 * h) / 6.0;
  const double i_rz = kRotorArmature + izz_peg + 1e-5;
  const double l = p.peg_length_mm * kMm;
  const double i_tilt = kRotorArmature + mpeg * ((2 * h) * (2 * h) + 4 * l * l) / 12.0;
  const double z0 = (p.start_height_mm + p.peg_length_mm) * kMm;

  s << "<mujoco model=\"ftskill_peg_in_hole\">\n";
  s << "  <compiler angle=\"radian\"/>\n";
  // Newton to 1e-8, not 1e-10: 6 % fewer solver iterations in contact, every seed Table row the
  // same, the Monte-Carlo figures within their spread (docs/performance.md, "Simulation").
  s << "  <option timestep=\"" << p.timestep_s
    << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"1\" solver=\"Newton\" iterations=\"100\""
       " tolerance=\"1e-8\" noslip_iterations=\"20\" gravity=\"0 0 -9.81\"/>\n";
  s << "  <size nstack=\"400000\" njmax=\"600\" nconmax=\"200\"/>\n";
  s << "  <default>\n    <geom condim=\"3\" friction=\"" << p.friction
    << " 0.005 0.0001\" solref=\"0.002 1\" solimp=\"0.99 0.999 1e-5 0.5 2\" margin=\"0\"/>\n  </default>\n";
  s << "  <worldbody>\n";
  const std::vector<HoleBox> hole = make_hole_boxes(p);
  if (hole_as_one_geom(p)) {
    // One stand-in geom whose collision functions (hole_collision.hpp) test the boxes of the
    // numeric "hole_boxes"; its bounding sphere covers the whole workspace.
    s << "    <geom name=\"hole\" type=\"ellipsoid\" size=\"" << kHoleGeomRadius << ' ' << kHoleGeomRadius << ' '
      << kHoleGeomRadius << "\" rgba=\"0.6 0.6 0.65 0\"/>\n";
  } else {
    for (const HoleBox& b : hole) write_box_geom(s, b);
  }
  s << "    <body name=\"carriage_x\" pos=\"0 0 " << z0 << "\">\n";
  s << "      <inertial pos=\"0 0 0\" mass=\"" << kCarriageMass << "\" diaginertia=\"1e-3 1e-3 1e-3\"/>\n";
  s << "      <joint name=\"x\" type=\"slide\" axis=\"1 0 0\" damping=\"" << damping(kl, m_x) << "\"/>\n";
  s << "      <body name=\"carriage_y\">\n";
  s << "        <inertial pos=\"0 0 0\" mass=\"" << kCarriageMass << "\" diaginertia=\"1e-3 1e-3 1e-3\"/>\n";
  s << "        <joint name=\"y\" type=\"slide\" axis=\"0 1 0\" damping=\"" << damping(kl, m_y) << "\"/>\n";
  s << "        <body name=\"carriage_z\">\n";
  s << "          <inertial pos=\"0 0 0\" mass=\"" << kCarriageMass << "\" diaginertia=\"1e-3 1e-3 1e-3\"/>\n";
  s << "          <joint name=\"z\" type=\"slide\" axis=\"0 0 1\" damping=\"" << damping(kt, m_z) << "\"/>\n";
  s << "          <body name=\"wrist\">\n";
  s << "            <inertial pos=\"0 0 0\" mass=\"" << kWristMass << "\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n";
  s << "            <joint name=\"rz\" type=\"hinge\" axis=\"0 0 1\" armature=\"" << kRotorArmature << "\" damping=\""
    << damping(p.k_rz_nm_per_rad, i_rz) << "\"/>\n";
  if (p.compliant_tilt) {
    s << "            <joint name=\"rx\" type=\"hinge\" axis=\"1 0 0\" armature=\"" << kRotorArmature
      << "\" damping=\"" << damping(p.k_tilt_nm_per_rad, i_tilt) << "\"/>\n";
    s << "            <joint name=\"ry\" type=\"hinge\" axis=\"0 1 0\" armature=\"" << kRotorArmature
      << "\" damping=\"" << damping(p.k_tilt_nm_per_rad, i_tilt) << "\"/>\n";
  }
  s << "          <body name=\"peg\">\n";
  write_peg(s, p);
  s << "          </body>\n          </body>\n        </body>\n      </body>\n    </body>\n";
  s << "  </worldbody>\n";
  if (hole_as_one_geom(p)) {
    // MuJoCo 2.2.2's parser fails on one long numeric: a count, then one numeric a box.
    s << "  <custom>\n    <numeric name=\"hole_boxes\" size=\"1\" data=\"" << hole.size() << "\"/>\n";
    for (const HoleBox& b : hole) {
      s << "    <numeric name=\"hole_" << b.name << "\" size=\"" << kHoleBoxNumbers << "\" data=\"";
      for (double v : b.centre) s << v << ' ';
      for (double v : b.rotation) s << v << ' ';
      for (double v : b.half) s << v << ' ';
      s << "\"/>\n";
    }
    s << "  </custom>\n";
  }
  s << "  <actuator>\n";
  s << "    <position name=\"x\" joint=\"x\" kp=\"" << kl << "\"/>\n";
  s << "    <position name=\"y\" joint=\"y\" kp=\"" << kl << "\"/>\n";
  s << "    <position name=\"z\" joint=\"z\" kp=\"" << kt << "\"/>\n";
  s << "    <position name=\"rz\" joint=\"rz\" kp=\"" << p.k_rz_nm_per_rad << "\"/>\n";
  if (p.compliant_tilt) {
    s << "    <position name=\"rx\" joint=\"rx\" kp=\"" << p.k_tilt_nm_per_rad << "\"/>\n";
    s << "    <position name=\"ry\" joint=\"ry\" kp=\"" << p.k_tilt_nm_per_rad << "\"/>\n";
  }
  s << "  </actuator>\n</mujoco>\n";
  return s.str();
}

}  // namespace ftskill::sim
