// ports/linux/sim/cell.hpp — the simulated peg-in-hole cell: a MuJoCo model of the hole, the peg
// and a compliant robot, with episode reset, incremental moves and the contact wrench. Host only.
//
// Conventions (every quantity the firmware or a test sees):
//   - World frame: origin at the hole axis on its top surface, z up. Offsets and the pose are the
//     peg axis relative to the hole axis: x, y (m), rz (rad); depth is how far the peg's bottom
//     face is below the top surface (m, negative above it).
//   - Tool frame: the peg's frame, origin at the centre of its top face (the F/T sensor's
//     measuring point), z along the peg axis pointing up (away from the hole), x/y turned by rz.
//   - contact_wrench(): the force and moment that the hole exerts ON THE PEG (sum of all contact
//     forces on the peg's geoms), expressed in the tool frame, moment about the tool origin.
//     Pressing down onto the part gives fz > 0; a peg displaced +x on the chamfer gets fx < 0
//     (pushed towards the hole centre); a peg turned +rz in a square hole gets mz < 0.
//     Gravity and the inertial forces of the peg are not in it (a tared, settled sensor).
//   - Moves: increments of the commanded pose in the tool frame (translation turned by the
//     commanded rz), applied as a step of the servo set-points; settle() steps the physics until
//     the robot is still.
//
// Cost: step() is one mj_step; a settled move is typically 40-150 steps. Not thread-safe (the
// narrow phase is installed process-wide; one Cell per thread is fine, the table is shared).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/motion.hpp"
#include "platform/wrench.hpp"
#include "sim/scene.hpp"

namespace ftskill::sim {

struct Offset {
  double dx_mm = 0, dy_mm = 0, drz_deg = 0;
};

struct Pose {
  double x_m = 0, y_m = 0, z_m = 0;  // peg top-face centre, world
  double rz_rad = 0;
  double rx_rad = 0, ry_rad = 0;     // tilt of the peg axis (0 unless compliant_tilt)
};

struct SettleResult {
  int steps = 0;
  bool settled = false;  // false when max_steps ran out first
};

class Cell {
 public:
  // Builds and loads the model once (validated parameters; throws std::invalid_argument on a bad
  // parameter, std::runtime_error when MuJoCo refuses the model) and installs the narrow phase.
  explicit Cell(const SceneParams& params);
  ~Cell();
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  const SceneParams& params() const { return params_; }
  const std::string& mjcf() const { return mjcf_; }

  // Start an episode: copies the saved initial state, places the peg at the offset with its
  // bottom start_height_mm above the top surface, servo set-points equal to the pose. O(model).
  void reset(const Offset& offset);

  // Increment the servo set-points, in the tool frame (see the conventions above).
  void command_increment(double dx_m, double dy_m, double dz_m, double drz_rad);
  // A motion primitive with the given step sizes (mm, degrees), as the robot executes it.
  void command_primitive(MotionPrimitive primitive, double step_mm, double step_deg);

  // One physics step (gravity compensation applied). Advances sim_time_s().
  void step();
  // Step until the robot is still (joint speeds below 0.1 mm/s and 1 mrad/s for min_steps in a
  // row) or max_steps ran out, then refresh the kinematics and contacts (mj_forward).
  SettleResult settle(int max_steps = 2000, int still_steps = 8);
  // True when the joints are currently still (same thresholds as settle()).
  bool still() const;
  // Recompute kinematics and contacts for the current state (mj_forward), as settle() does at its
  // end: after stepping by hand, call it before reading the wrench.
  void refresh();

  // Contact wrench on the peg, tool frame (see the conventions above). From the current contacts.
  Wrench contact_wrench() const;
  Pose pose() const;
  // A world-frame vector expressed in the tool frame.
  void world_vector_in_tool(const double world[3], double tool[3]) const;
  double depth_m() const;
  // The peg is in the hole: its tip at three-quarter depth AND the tip's centre inside the hole's
  // opening (|x|, |y| within half the hole's width). The depth alone is not enough: a peg walked
  // off the part (its walls are a few mm thick) drops to that depth beside it.
  bool inserted() const;
  double sim_time_s() const;
  double commanded_rz_rad() const;
  int contact_count() const;
  long long steps_total() const { return steps_total_; }

  // Number of contacts whose point lies outside both geoms by more than tol (a "ghost" check for
  // tests): box geoms, and a box against the hole's stand-in geom (a point inside one of its boxes).
  int ghost_contacts(double tol_m = 1e-6) const;
  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_; }

 private:
  void apply_gravity_compensation();

  SceneParams params_;
  std::string mjcf_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  mjData* initial_ = nullptr;
  int peg_body_ = -1;
  int ft_site_ = -1;
  int qx_ = 0, qy_ = 0, qz_ = 0, qrz_ = 0, qrx_ = -1, qry_ = -1;  // qpos addresses
  int vx_ = 0, vy_ = 0, vz_ = 0, vrz_ = 0, vrx_ = -1, vry_ = -1;  // dof addresses
  long long steps_total_ = 0;
  bool gravity_constant_ = false;       // no tilt hinges: the compensation is the same every step
  std::vector<mjtNum> gravity_qfrc_;    // that compensation (nv), from the constructor
};

}  // namespace ftskill::sim
