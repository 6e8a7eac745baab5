// ports/linux/som/planar_peg.hpp — the planar peg-in-hole of seed 003 §4: the contact states p1-p6
// of a rectangular peg at a chamferless rectangular hole with clearance and no friction, and the
// wrench a force sensor on the peg's upper face measures in each (`ftskill som planar-states`).
//
// The plane. World X across the hole, Y up; the top surface is y = 0 outside the hole
// (|x| >= hole half-width b), the walls are x = -b and x = +b down to the hole's bottom y = -depth.
// The peg (width 2a < 2b, length L) has its pose as the centre P of its bottom face and its angle
// theta with the Y axis (counter-clockwise positive): its axis e_z = (-sin, cos), its across axis
// e_x = (cos, sin); the sensor sits at P + L e_z. The measured wrench is the contact wrench ON THE
// PEG in the tool frame of the board (docs/conventions.md): fx along e_x, fz along e_z, my the moment
// about the tool y axis (e_z x e_x), my = rz fx - rx fz with r from the sensor to the contact.
//
// The states (docs/som.md "The planar peg" has the picture and the reasons). Each is a contact of
// named features; every other feature is clear of the parts (checked: no corner of either part
// inside the other, no point of the peg's outline inside the solid). The primed state is the
// mirror image (x -> -x: fx, my and theta change sign).
//   p1  the hole's left edge on the peg's bottom face, in the face's left half (the peg mostly over
//       the hole, its left corner up): the force is along the peg's own axis.
//   p2  the peg's bottom-left corner on the left wall, the peg in the hole: the force is across the
//       hole (+X).
//   p3  the peg's bottom-left corner on the hole's bottom, the peg tilted in the hole: the force is
//       vertical.
//   p4  the peg's bottom-right corner on the top surface, right of the hole: the force is vertical.
//   p5  the hole's right edge on the peg's right side, the peg in the hole leaning over it: the
//       force is across the peg (-e_x).
//   p6  two points, the peg wedged in the hole: the bottom-left corner on the left wall and the
//       hole's right edge on the peg's right side.
// Forces are drawn uniformly per contact in [min_force_n, max_force_n] (a two-point contact draws
// each; a frictionless contact takes only its normal, so any push is the sum of the normals).
//
// Cost: a sample is a few rejection draws of the pose (each a few hundred point tests). Host only.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace ftskill::somhost {

struct PlanarPegGeometry {
  double peg_width_mm = 20.0;
  double peg_length_mm = 30.0;  // the sensor above the bottom face: L tan(15 deg) < peg_width / 2
  double clearance_mm = 1.0;    // hole width minus peg width
  double hole_depth_mm = 20.0;
  double max_angle_deg = 15.0;  // the seed's "restricted to a maximum of 15 degrees"
  double min_force_n = 2.0;
  double max_force_n = 20.0;
  double noise_n = 0.05;        // Gaussian sensor noise, sigma
  double noise_nm = 0.002;
};

constexpr int kPlanarStateCount = 6;

struct PlanarState {
  int number = 1;         // 1..6
  bool mirrored = false;  // the primed state
  std::string name() const;  // "p1" or "p1'"
};
// Parses "p1".."p6" with an optional "'" (mirror); nullopt otherwise.
std::optional<PlanarState> parse_planar_state(const std::string& s);

struct PlanarSample {
  double fx = 0, fz = 0, my = 0;  // N, N, N m (tool frame, contact wrench on the peg)
  double angle_deg = 0;           // theta
  double x_mm = 0, y_mm = 0;      // P, the bottom face's centre
};

// One random configuration of the state and its wrench (with the noise). Throws
// std::runtime_error when the geometry leaves the state no configuration (e.g. no clearance).
PlanarSample sample_planar_state(const PlanarState& state, const PlanarPegGeometry& g, std::mt19937_64& rng);

// The exact wrench (no noise) of contact forces `force_n` along the state's normals at the pose
// (x_mm, y_mm, angle_deg), and whether that pose is a valid configuration of the state: its
// contact features touch (within 1e-6 mm) and nothing else overlaps. Exposed for the tests.
struct PlanarCheck {
  bool valid = false;
  PlanarSample wrench;
};
PlanarCheck planar_wrench(const PlanarState& state, const PlanarPegGeometry& g, double x_mm, double y_mm,
                          double angle_deg, const std::array<double, 2>& force_n);

}  // namespace ftskill::somhost
