// ports/linux/sim/scene.hpp — parameters of the simulated peg-in-hole cell and the MuJoCo model
// (MJCF text) built from them. Host only.
//
// Geometry (metres inside, millimetres and degrees in the parameters, as an integrator states
// them). The hole's top surface is the plane z = 0, its axis the world z axis. The hole is any
// convex cross-section (square, 48-facet circle, square with one corner rounded) made of boxes in
// the world body: per facet a wall box, a chamfer wedge (a box rotated 45 degrees) and a top box
// behind the chamfer. Each box lies behind its own facet plane, so the union is exactly the
// material outside the convex hole whatever the boxes' tangential overlap
// (docs/experiments.md, "The cell (ports/linux/sim)").
//
// The robot: slide joints x, y, z and a hinge rz (optionally rx, ry at the wrist), each driven by
// a position servo of finite stiffness with near-critical damping, so commanded and actual pose
// differ under contact as on a compliant industrial arm. The peg hangs from the wrist; the
// wrist-to-peg interface is where the F/T sensor sits (site "ft", the peg's top face centre).
#pragma once

#include <string>
#include <vector>

namespace ftskill::sim {

enum class PegShape { kSquare, kCircle, kRadiusedSquare };

// Parses "square", "circle", "radiused-square". Throws std::invalid_argument naming the value.
PegShape parse_peg_shape(const std::string& name);
const char* to_string(PegShape shape);

struct SceneParams {
  PegShape peg = PegShape::kSquare;
  double peg_size_mm = 25.0;       // side of the square / diameter of the circle
  double corner_radius_mm = 12.5;  // radiused-square: radius of the one rounded corner (+x,+y)
  double peg_length_mm = 50.0;     // three-quarter depth = 0.75 of this
  double clearance_mm = 0.1;       // diametral (hole size - peg size)
  double chamfer_mm = 5.0;         // 45-degree chamfer width; 0 = chamferless
  double hole_depth_mm = 45.0;     // below the top surface; must exceed three-quarter depth
  double friction = 0.3;           // Coulomb coefficient, aluminium on aluminium (lubricated-ish)
  int circle_facets = 48;          // facets of a round hole (and of the rounded corner: facets/4)
  double start_height_mm = 4.0;    // peg bottom above the top surface at the start of an episode
  double density_kg_m3 = 2700.0;   // aluminium
  // Write the hole as one box geom a box instead of one stand-in geom over the box table
  // (hole_as_one_geom()). The contacts are the same; kept to check that, and for a viewer.
  bool hole_box_geoms = false;

  // Robot servos (finite stiffness: the arm is compliant).
  double k_translation_n_per_m = 5.0e4;
  // The x and y servos' own stiffness (a laterally compliant wrist, as a remote-centre-compliance
  // device or a fixture's flexible claws give); 0: k_translation_n_per_m.
  double k_lateral_n_per_m = 0.0;
  double k_rz_nm_per_rad = 100.0;
  bool compliant_tilt = false;     // add rx, ry hinges at the wrist
  double k_tilt_nm_per_rad = 200.0;
  double damping_ratio = 1.0;

  // Solver (docs/platform-facts.md, "Solver options the cell uses": what held at 0.1 mm clearance).
  double timestep_s = 0.0005;

  double three_quarter_depth_mm() const { return 0.75 * peg_length_mm; }

  // Throws std::invalid_argument with a message naming the parameter, its value and the valid
  // range when any parameter is outside it (e.g. "clearance_mm = -0.1: must be > 0 and < 5").
  void validate() const;
};

// The MJCF text of the scene. Calls validate() first (so it throws like it).
std::string build_mjcf(const SceneParams& p);

// One box of the hole's material, in world coordinates.
struct HoleBox {
  std::string name;       // "wall<i>", "top<i>", "chamfer<i>", "floor"
  double centre[3];
  double rotation[9];     // row-major; the columns are the box's axes
  double half[3];
};

// The boxes of the hole (per facet wall, top, chamfer wedge; the top and wedge only with a
// chamfer; then the floor). Calls validate() first.
std::vector<HoleBox> hole_boxes(const SceneParams& p);

// Whether build_mjcf() writes the hole as one stand-in geom (type ellipsoid, named "hole") plus
// the numerics "hole_boxes" (the count) and "hole_<box name>" (kHoleBoxNumbers numbers a box:
// centre, rotation, half sizes) instead of one box geom a box. True unless hole_box_geoms: MuJoCo
// then poses, culls and calls one geom pair instead of one a box, which was most of the circle's
// and the radiused square's physics time (145 and 101 boxes) and about 7 % of the square's (13
// boxes) (docs/performance.md, "Simulation"). The stand-in's collision functions are
// hole_collision.hpp's; the square's contacts are the same (in another order, so the solver
// differs in its last bits; its Table rows and Monte-Carlo figures came out the same).
bool hole_as_one_geom(const SceneParams& p);
inline constexpr int kHoleBoxNumbers = 15;
inline constexpr double kHoleGeomRadius = 0.2;  // m: the stand-in's bounding sphere covers the workspace

// Masses of the moving bodies, for the servo damping and gravity compensation.
double peg_mass_kg(const SceneParams& p);

}  // namespace ftskill::sim
