// ports/linux/sim/cylinder_collision.hpp — our cylinder-box narrow phase for MuJoCo 2.2.2.
//
// Why: MuJoCo 2.2.2 sends cylinder-box pairs through libccd (a general convex test), which gives
// one contact per pair, so a side lying on a wall carries a wrong moment (docs/platform-facts.md,
// "Cylinder-box contacts"). This one is a separating-axis test followed by feature clipping:
//   axes tried: the box's 3 face normals, the cylinder's axis, the axis crossed with the box's 3
//   edge directions (side against edge), and the 8 directions from the cylinder's axis to the
//   box's vertices (side against vertex). The largest separation names the contact; face axes are
//   preferred, then the cylinder axis, unless a later axis separates clearly more (5 % and 1 um),
//   so resting contacts do not flicker.
//   - box face: the cylinder's feature nearest the face. Its axis within 60 degrees of the face
//     normal: the near cap, clipped to the face exactly (the cap's rim sampled every 45 degrees
//     from its deepest point, the rim's crossings of the face's edges, the face's corners that lie
//     over the cap); otherwise the side line nearest the face, clipped to the face (two points,
//     one when it is tilted into the face). Every point below the face (dist <= margin) counts.
//   - cylinder axis: the box's face most anti-parallel to the cap, clipped to the cap's disk the
//     same way.
//   - side against edge or vertex: one contact at the closest points.
// Rim-against-edge axes are not tried; at a convex edge of the hole the nearest tried axis stands
// in (within 22.5 degrees for the hole's 45-degree chamfer edges), so such a contact may start
// up to 8 % of its gap early. Every face contact lies on the cylinder and over the box's face;
// normals point from geom 1 (the cylinder) to geom 2 (the box), MuJoCo's convention; dist < 0 is
// penetration; pos is the midpoint between the two surfaces; the full contact frame is filled.
//
// Cost: the radial test below (one square root, about 30 flops) rejects nearly every pair of a
// hole; otherwise up to 15 axis projections (about 300 flops, 9 square roots), and a face
// contact adds at most 20 candidate points. No allocation, no state.
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>

namespace ftskill::sim {

// Most contacts collide_cylinder_and_box() writes for one pair (8 rim samples, 8 crossings, 4 corners).
inline constexpr int kCylinderBoxMaxContacts = 20;

// The narrow-phase function (mjfCollision) for geom 1 a cylinder and geom 2 a box; writes at most
// kCylinderBoxMaxContacts (< mjMAXCONPAIR) contacts.
int collide_cylinder_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

// Geometry-only form: cylinder (centre, row-major rotation whose third column is its axis,
// radius, half length) against box (centre, rotation, half sizes). Writes at most max_contacts
// contacts (pos, frame, dist) and returns how many; 0 when separated by more than margin.
int collide_cylinder_and_box(const mjtNum pc[3], const mjtNum rc[9], mjtNum radius, mjtNum half_length,
                             const mjtNum pb[3], const mjtNum rb[9], const mjtNum hb[3], mjtNum margin, mjContact* con,
                             int max_contacts);

// The box's reach along w times |w| (w need not be unit).
inline mjtNum box_reach(const mjtNum r[9], const mjtNum h[3], const mjtNum w[3]) {
  return h[0] * std::fabs(r[0] * w[0] + r[3] * w[1] + r[6] * w[2]) +
         h[1] * std::fabs(r[1] * w[0] + r[4] * w[1] + r[7] * w[2]) +
         h[2] * std::fabs(r[2] * w[0] + r[5] * w[1] + r[8] * w[2]);
}

// w = the part of pb - p square to the third column of r (a geom's long axis); returns |w|.
inline mjtNum across_axis(const mjtNum p[3], const mjtNum r[9], const mjtNum pb[3], mjtNum w[3]) {
  const mjtNum d[3] = {pb[0] - p[0], pb[1] - p[1], pb[2] - p[2]};
  const mjtNum along = d[0] * r[2] + d[1] * r[5] + d[2] * r[8];
  for (int i = 0; i < 3; ++i) w[i] = d[i] - along * r[2 + 3 * i];
  return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

// True when the direction from the cylinder's axis to the box's centre, square to the axis,
// separates them by more than margin (arguments as collide_cylinder_and_box's). It rejects nearly
// every pair of a hole (a wall, top or chamfer box lies radially outside the peg) with one square
// root and a few products, so callers run it first, inline, before the full test (which runs it
// again). False when the box's centre is on the axis.
inline bool cylinder_box_apart_radially(const mjtNum pc[3], const mjtNum rc[9], mjtNum radius, const mjtNum pb[3],
                                        const mjtNum rb[9], const mjtNum hb[3], mjtNum margin) {
  mjtNum w[3];
  const mjtNum len = across_axis(pc, rc, pb, w);
  return len > 1e-9 && len - radius - box_reach(rb, hb, w) / len > margin;
}

}  // namespace ftskill::sim
