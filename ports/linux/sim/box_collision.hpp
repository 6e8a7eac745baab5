// ports/linux/sim/box_collision.hpp — the replacement box-box narrow phase for MuJoCo 2.2.2.
//
// Why: MuJoCo 2.2.2's own box-box test emits "ghost" contacts (points outside both boxes) when
// flat faces touch, which corrupts the moments at 0.1 mm clearance (docs/platform-facts.md,
// "Box-box ghost contacts"). This one is a separating-axis test over the 15 axes followed by face clipping:
//   - face axis (one of either box's 3): the incident face of the other box, the face most
//     anti-parallel to the normal, is clipped (Sutherland-Hodgman) against the side planes of the
//     reference face; every clipped vertex below the reference face is a contact (up to 8).
//   - edge-edge axis (a cross product): one contact at the closest points of the two edges.
// Face axes are preferred unless an edge axis separates clearly more (5 % and 1 um), so resting
// flat faces never flicker to an edge contact. Every contact lies on the incident box's surface
// and inside the reference box's face: no ghosts. Normals point from geom 1 to geom 2 (MuJoCo's
// convention); dist < 0 is penetration; pos is the midpoint; the full contact frame is filled.
//
// Also installed: our cylinder-box narrow phase (cylinder_collision.hpp) in place of MuJoCo's
// libccd test, which gave one contact per pair.
//
// install_box_collision() patches the process-wide mjCOLLISIONFUNC table (box-box and
// cylinder-box); idempotent; call it before the first mj_step. Cost of one box pair: 15 axis
// projections (about 200 flops) when separated, plus clipping of one quad against 4 planes when
// touching.
#pragma once

#include <mujoco/mujoco.h>

namespace ftskill::sim {

// The narrow-phase function itself (mjfCollision), exposed for tests.
int collide_box_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

// Geometry-only form: box a (centre, row-major rotation, half sizes) against box b. Writes at
// most max_contacts contacts (pos, frame, dist) and returns how many.
int collide_boxes(const mjtNum pa[3], const mjtNum ra[9], const mjtNum ha[3], const mjtNum pb[3], const mjtNum rb[9],
                  const mjtNum hb[3], mjtNum margin, mjContact* con, int max_contacts);

void install_box_collision();

}  // namespace ftskill::sim
