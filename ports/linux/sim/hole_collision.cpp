// ports/linux/sim/hole_collision.cpp — the hole's boxes behind one stand-in geom (see
// hole_collision.hpp).
#include "sim/hole_collision.hpp"

#include <cmath>
#include <cstring>

#include "sim/box_collision.hpp"
#include "sim/cylinder_collision.hpp"
#include "sim/scene.hpp"

namespace ftskill::sim {
namespace {

int at_most(int a, int b) { return a < b ? a : b; }

// True when one of the hole box's face normals (unit: no square root) separates it from the peg
// box by more than margin; a wall's or top's own normal nearly always does.
bool apart_along_hole_box_faces(const mjtNum pp[3], const mjtNum rp[9], const mjtNum hp[3], const mjtNum pb[3],
                                const mjtNum rb[9], const mjtNum hb[3], mjtNum margin) {
  const mjtNum d[3] = {pb[0] - pp[0], pb[1] - pp[1], pb[2] - pp[2]};
  for (int i = 0; i < 3; ++i) {
    const mjtNum u[3] = {rb[i], rb[3 + i], rb[6 + i]};
    if (std::fabs(d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) - hb[i] - box_reach(rp, hp, u) > margin) return true;
  }
  return false;
}

// The boxes' radial pre-test (cylinder_box_apart_radially()'s for a box peg): true when the
// direction from the peg box's long axis to the hole box's centre, square to that axis, separates
// them by more than margin. Rejects the hole's wall, top and chamfer boxes around the peg with one
// square root, before the full separating-axis test.
bool boxes_apart_radially(const mjtNum pp[3], const mjtNum rp[9], const mjtNum hp[3], const mjtNum pb[3],
                          const mjtNum rb[9], const mjtNum hb[3], mjtNum margin) {
  mjtNum w[3];
  const mjtNum len = across_axis(pp, rp, pb, w);
  if (len <= 1e-9) return false;
  return len - (box_reach(rp, hp, w) + box_reach(rb, hb, w)) / len > margin;  // w unnormalised
}

}  // namespace

const mjtNum* hole_table(const mjModel* m, int& boxes) {
  boxes = 0;
  if (m->nnumeric < 2 || std::strcmp(m->names + m->name_numericadr[0], "hole_boxes") != 0) return nullptr;
  const int n = static_cast<int>(m->numeric_data[m->numeric_adr[0]]);
  if (n < 1 || n > m->nnumeric - 1) return nullptr;
  boxes = n;
  return m->numeric_data + m->numeric_adr[1];
}

int collide_hole_cylinder(const mjModel* m, const mjData* d, mjContact* con, int /*g1*/, int g2, mjtNum margin) {
  int boxes = 0;
  const mjtNum* table = hole_table(m, boxes);
  const mjtNum* pc = d->geom_xpos + 3 * g2;
  const mjtNum* rc = d->geom_xmat + 9 * g2;
  const mjtNum r = m->geom_size[3 * g2], h = m->geom_size[3 * g2 + 1];
  int n = 0;
  for (int i = 0; i < boxes && n < mjMAXCONPAIR; ++i) {
    const mjtNum* b = table + kHoleBoxNumbers * i;  // centre, rotation, half sizes
    if (cylinder_box_apart_radially(pc, rc, r, b, b + 3, b + 12, margin)) continue;
    n += collide_cylinder_and_box(pc, rc, r, h, b, b + 3, b + 12, margin, con + n,
                                  at_most(kCylinderBoxMaxContacts, mjMAXCONPAIR - n));
  }
  // collide_cylinder_and_box's normals point from the cylinder to the box: turn them (and the
  // first tangent, keeping the frame right-handed) to point from the stand-in to the cylinder.
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 6; ++k) con[j].frame[k] = -con[j].frame[k];
  }
  return n;
}

int collide_hole_box(const mjModel* m, const mjData* d, mjContact* con, int /*g1*/, int g2, mjtNum margin) {
  int boxes = 0;
  const mjtNum* table = hole_table(m, boxes);
  const mjtNum* pb = d->geom_xpos + 3 * g2;
  const mjtNum* rb = d->geom_xmat + 9 * g2;
  const mjtNum* hb = m->geom_size + 3 * g2;
  int n = 0;
  for (int i = 0; i < boxes && n < mjMAXCONPAIR; ++i) {
    const mjtNum* b = table + kHoleBoxNumbers * i;
    if (apart_along_hole_box_faces(pb, rb, hb, b, b + 3, b + 12, margin)) continue;
    if (boxes_apart_radially(pb, rb, hb, b, b + 3, b + 12, margin)) continue;
    // The hole's box first, as geom 1 of the box-geom scene: normals from the hole to the peg.
    n += collide_boxes(b, b + 3, b + 12, pb, rb, hb, margin, con + n, at_most(8, mjMAXCONPAIR - n));
  }
  return n;
}

void install_hole_collision() {
  mjCOLLISIONFUNC[mjGEOM_ELLIPSOID][mjGEOM_CYLINDER] = collide_hole_cylinder;
  mjCOLLISIONFUNC[mjGEOM_ELLIPSOID][mjGEOM_BOX] = collide_hole_box;
}

}  // namespace ftskill::sim
