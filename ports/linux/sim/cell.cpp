// ports/linux/sim/cell.cpp — see cell.hpp.
#include "sim/cell.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sim/box_collision.hpp"
#include "sim/hole_collision.hpp"

namespace ftskill::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kStillSpeed = 1e-4;     // m/s
constexpr double kStillRate = 1e-3;      // rad/s

mjModel* load_from_text(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "ftskill_cell.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  }
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1000] = {};
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo refused the generated scene: ") + error);
  return m;
}

int joint_id(const mjModel* m, const char* name, bool required) {
  const int id = mj_name2id(m, mjOBJ_JOINT, name);
  if (id < 0 && required) throw std::runtime_error(std::string("scene has no joint ") + name);
  return id;
}

// Is the world point p inside the box given by centre c, row-major rotation r, half sizes h?
bool inside_box_numbers(const mjtNum* c, const mjtNum* r, const mjtNum* h, const mjtNum p[3], double tol) {
  const mjtNum v[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  for (int i = 0; i < 3; ++i) {
    const mjtNum local = v[0] * r[i] + v[1] * r[3 + i] + v[2] * r[6 + i];
    if (std::fabs(local) > h[i] + tol) return false;
  }
  return true;
}

// Is the world point p inside box geom g (with tolerance)?
bool inside_box(const mjModel* m, const mjData* d, int g, const mjtNum p[3], double tol) {
  return inside_box_numbers(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m->geom_size + 3 * g, p, tol);
}

// Is p inside one of the boxes of the hole's table (scene.hpp, hole_as_one_geom())?
bool inside_hole_table(const mjModel* m, const mjtNum p[3], double tol) {
  int n = 0;
  const mjtNum* table = hole_table(m, n);
  for (int i = 0; i < n; ++i) {
    const mjtNum* b = table + kHoleBoxNumbers * i;
    if (inside_box_numbers(b, b + 3, b + 12, p, tol)) return true;
  }
  return false;
}

}  // namespace

Cell::Cell(const SceneParams& params) : params_(params), mjcf_(build_mjcf(params)) {
  install_box_collision();
  install_hole_collision();
  model_ = load_from_text(mjcf_);
  data_ = mj_makeData(model_);
  initial_ = mj_makeData(model_);
  if (data_ == nullptr || initial_ == nullptr) throw std::runtime_error("MuJoCo: cannot allocate mjData");
  peg_body_ = mj_name2id(model_, mjOBJ_BODY, "peg");
  ft_site_ = mj_name2id(model_, mjOBJ_SITE, "ft");
  const int jx = joint_id(model_, "x", true), jy = joint_id(model_, "y", true), jz = joint_id(model_, "z", true),
            jrz = joint_id(model_, "rz", true);
  qx_ = model_->jnt_qposadr[jx];
  qy_ = model_->jnt_qposadr[jy];
  qz_ = model_->jnt_qposadr[jz];
  qrz_ = model_->jnt_qposadr[jrz];
  vx_ = model_->jnt_dofadr[jx];
  vy_ = model_->jnt_dofadr[jy];
  vz_ = model_->jnt_dofadr[jz];
  vrz_ = model_->jnt_dofadr[jrz];
  const int jrx = joint_id(model_, "rx", false), jry = joint_id(model_, "ry", false);
  if (jrx >= 0) {
    qrx_ = model_->jnt_qposadr[jrx];
    vrx_ = model_->jnt_dofadr[jrx];
    qry_ = model_->jnt_qposadr[jry];
    vry_ = model_->jnt_dofadr[jry];
  }
  // Without the tilt hinges every dof is a slide or the hinge about z through the bodies' centres
  // of mass (scene.cpp), so the compensating forces do not depend on the pose: work them out once.
  // J^T f of a vertical force on the rz hinge is an exact zero, so the cached vector equals, bit for
  // bit, what the per-step computation gives.
  mj_forward(model_, data_);
  apply_gravity_compensation();  // needs the kinematics (mj_jac)
  gravity_qfrc_.assign(data_->qfrc_applied, data_->qfrc_applied + model_->nv);
  gravity_constant_ = jrx < 0;
  mju_zero(data_->qfrc_applied, model_->nv);  // as before: step() applies it
  mj_copyData(initial_, model_, data_);
}

Cell::~Cell() {
  if (initial_ != nullptr) mj_deleteData(initial_);
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void Cell::reset(const Offset& o) {
  mj_copyData(data_, model_, initial_);
  data_->qpos[qx_] = o.dx_mm * 1e-3;
  data_->qpos[qy_] = o.dy_mm * 1e-3;
  data_->qpos[qrz_] = o.drz_deg * kDegToRad;
  // Actuators are in the order x, y, z, rz [, rx, ry] (scene.cpp).
  data_->ctrl[0] = data_->qpos[qx_];
  data_->ctrl[1] = data_->qpos[qy_];
  data_->ctrl[2] = data_->qpos[qz_];
  data_->ctrl[3] = data_->qpos[qrz_];
  mj_forward(model_, data_);
}

void Cell::command_increment(double dx, double dy, double dz, double drz) {
  const double c = std::cos(data_->ctrl[3]), s = std::sin(data_->ctrl[3]);
  data_->ctrl[0] += c * dx - s * dy;
  data_->ctrl[1] += s * dx + c * dy;
  data_->ctrl[2] += dz;
  data_->ctrl[3] += drz;
}

void Cell::command_primitive(MotionPrimitive primitive, double step_mm, double step_deg) {
  const MotionDirection d = motion_direction(primitive);
  const double t = step_mm * 1e-3, r = step_deg * kDegToRad;
  command_increment(d.axis[0] * t, d.axis[1] * t, d.axis[2] * t, d.axis[5] * r);
}

void Cell::apply_gravity_compensation() {
  if (gravity_constant_) {
    mju_copy(data_->qfrc_applied, gravity_qfrc_.data(), model_->nv);
    return;
  }
  mju_zero(data_->qfrc_applied, model_->nv);
  for (int b = 1; b < model_->nbody; ++b) {
    const mjtNum f[3] = {-model_->opt.gravity[0] * model_->body_mass[b], -model_->opt.gravity[1] * model_->body_mass[b],
                         -model_->opt.gravity[2] * model_->body_mass[b]};
    const mjtNum zero[3] = {0, 0, 0};
    mj_applyFT(model_, data_, f, zero, data_->xipos + 3 * b, b, data_->qfrc_applied);
  }
}

void Cell::step() {
  apply_gravity_compensation();
  mj_step(model_, data_);
  ++steps_total_;
}

bool Cell::still() const {
  for (int i = 0; i < model_->nv; ++i) {
    const bool slide = model_->jnt_type[model_->dof_jntid[i]] == mjJNT_SLIDE;
    if (std::fabs(data_->qvel[i]) > (slide ? kStillSpeed : kStillRate)) return false;
  }
  return true;
}

SettleResult Cell::settle(int max_steps, int still_steps) {
  SettleResult r;
  int run = 0;
  while (r.steps < max_steps) {
    step();
    ++r.steps;
    run = still() ? run + 1 : 0;
    if (run >= still_steps) {
      r.settled = true;
      break;
    }
  }
  mj_forward(model_, data_);
  return r;
}

void Cell::refresh() { mj_forward(model_, data_); }

Wrench Cell::contact_wrench() const {
  // Sum of contact forces on the peg's geoms, world frame, moment about the sensor site.
  const mjtNum* o = data_->site_xpos + 3 * ft_site_;
  mjtNum f[3] = {0, 0, 0}, mo[3] = {0, 0, 0};
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (c.efc_address < 0) continue;
    const bool g1_peg = model_->geom_bodyid[c.geom1] == peg_body_;
    const bool g2_peg = model_->geom_bodyid[c.geom2] == peg_body_;
    if (g1_peg == g2_peg) continue;
    mjtNum local[6];
    mj_contactForce(model_, data_, i, local);
    // local is in the contact frame and is the force geom1 exerts on geom2 (normal along frame[0..2],
    // from geom1 to geom2); frame rows are the axes.
    mjtNum world[3];
    for (int k = 0; k < 3; ++k) {
      world[k] = local[0] * c.frame[k] + local[1] * c.frame[3 + k] + local[2] * c.frame[6 + k];
    }
    const mjtNum sign = g2_peg ? 1.0 : -1.0;
    const mjtNum r[3] = {c.pos[0] - o[0], c.pos[1] - o[1], c.pos[2] - o[2]};
    mjtNum fw[3] = {sign * world[0], sign * world[1], sign * world[2]};
    f[0] += fw[0];
    f[1] += fw[1];
    f[2] += fw[2];
    mo[0] += r[1] * fw[2] - r[2] * fw[1];
    mo[1] += r[2] * fw[0] - r[0] * fw[2];
    mo[2] += r[0] * fw[1] - r[1] * fw[0];
  }
  // To the tool frame: R^T v with R the site's rotation (row-major xmat).
  const mjtNum* R = data_->site_xmat + 9 * ft_site_;
  Wrench w;
  w.fx = static_cast<float>(R[0] * f[0] + R[3] * f[1] + R[6] * f[2]);
  w.fy = static_cast<float>(R[1] * f[0] + R[4] * f[1] + R[7] * f[2]);
  w.fz = static_cast<float>(R[2] * f[0] + R[5] * f[1] + R[8] * f[2]);
  w.mx = static_cast<float>(R[0] * mo[0] + R[3] * mo[1] + R[6] * mo[2]);
  w.my = static_cast<float>(R[1] * mo[0] + R[4] * mo[1] + R[7] * mo[2]);
  w.mz = static_cast<float>(R[2] * mo[0] + R[5] * mo[1] + R[8] * mo[2]);
  w.timestamp_us = static_cast<std::uint64_t>(data_->time * 1e6 + 0.5);
  return w;
}

Pose Cell::pose() const {
  Pose p;
  const mjtNum* o = data_->site_xpos + 3 * ft_site_;
  p.x_m = o[0];
  p.y_m = o[1];
  p.z_m = o[2];
  p.rz_rad = data_->qpos[qrz_];
  if (qrx_ >= 0) {
    p.rx_rad = data_->qpos[qrx_];
    p.ry_rad = data_->qpos[qry_];
  }
  return p;
}

void Cell::world_vector_in_tool(const double v[3], double out[3]) const {
  const mjtNum* R = data_->site_xmat + 9 * ft_site_;
  for (int i = 0; i < 3; ++i) out[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
}

double Cell::depth_m() const {
  // The peg's bottom face centre: the site minus the peg length along the peg axis.
  const mjtNum* o = data_->site_xpos + 3 * ft_site_;
  const mjtNum* R = data_->site_xmat + 9 * ft_site_;
  const double l = params_.peg_length_mm * 1e-3;
  return -(o[2] - l * R[8]);
}

bool Cell::inserted() const {
  const mjtNum* o = data_->site_xpos + 3 * ft_site_;
  const mjtNum* R = data_->site_xmat + 9 * ft_site_;
  const double l = params_.peg_length_mm * 1e-3;
  const double tip_x = o[0] - l * R[2], tip_y = o[1] - l * R[5];
  const double half_hole = 0.5 * (params_.peg_size_mm + params_.clearance_mm) * 1e-3;
  return depth_m() >= params_.three_quarter_depth_mm() * 1e-3 && std::fabs(tip_x) <= half_hole &&
         std::fabs(tip_y) <= half_hole;
}

double Cell::sim_time_s() const { return data_->time; }
double Cell::commanded_rz_rad() const { return data_->ctrl[3]; }
int Cell::contact_count() const { return data_->ncon; }

int Cell::ghost_contacts(double tol) const {
  int ghosts = 0;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    // The midpoint of a genuine contact lies within tol + |dist| of both boxes.
    const double t = tol + std::fabs(c.dist);
    const int type1 = model_->geom_type[c.geom1], type2 = model_->geom_type[c.geom2];
    if (type1 == mjGEOM_ELLIPSOID && type2 == mjGEOM_BOX) {  // the hole's stand-in (hole_collision.hpp)
      if (!inside_hole_table(model_, c.pos, t) || !inside_box(model_, data_, c.geom2, c.pos, t)) ++ghosts;
      continue;
    }
    if (type1 != mjGEOM_BOX || type2 != mjGEOM_BOX) continue;
    if (!inside_box(model_, data_, c.geom1, c.pos, t) || !inside_box(model_, data_, c.geom2, c.pos, t)) ++ghosts;
  }
  return ghosts;
}

}  // namespace ftskill::sim
