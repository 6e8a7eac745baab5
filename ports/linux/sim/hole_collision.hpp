// ports/linux/sim/hole_collision.hpp — the hole as one geom: collision of a peg's cylinder or box
// against every box of the hole, for the scenes that build_mjcf() writes with one stand-in geom
// (scene.hpp, hole_as_one_geom(): the circle's 145 boxes, the radiused square's 101).
//
// Why: with one box geom a box, MuJoCo 2.2.2 poses every box (mj_kinematics), sphere-tests it and
// calls the narrow phase for it at every step; for the 48-facet hole that per-geom work, not the
// contact tests, was most of the physics time. Here MuJoCo sees one pair (stand-in, peg geom) and
// this loop tests the static boxes the model carries as numerics (numeric 0 "hole_boxes" holds
// their count, numerics 1 to count one box each: centre, rotation, half sizes in world
// coordinates, scene.hpp's kHoleBoxNumbers numbers) with our narrow phases: the cylinder through the
// inline radial pre-test and collide_cylinder_and_box(), a box through collide_boxes(). The
// contacts are exactly those the same narrow phases give for the box geoms, with the normal
// turned to point from geom 1 (the stand-in, type ellipsoid) to geom 2 (the peg geom). At most
// mjMAXCONPAIR contacts a peg geom (the later boxes' contacts are dropped beyond it; the cell's
// contacts are a few dozen at most).
//
// install_hole_collision() sets mjCOLLISIONFUNC[ellipsoid][cylinder] and [ellipsoid][box],
// process-wide: no scene of this cell has another ellipsoid. Idempotent; before the first mj_step.
// Cost a step: one radial test (about 30 flops and a square root) a box for a cylinder, the
// separating-axis test's first axes for a box. A model without "hole_boxes" gives no contacts.
#pragma once

#include <mujoco/mujoco.h>

namespace ftskill::sim {

// The hole's box table of a model and how many boxes it holds (nullptr and 0 when the model has
// none): numeric 0 "hole_boxes" holds the count, numerics 1 to count one box each, contiguous,
// kHoleBoxNumbers numbers a box (centre, row-major rotation, half sizes). O(1).
const mjtNum* hole_table(const mjModel* m, int& boxes);

int collide_hole_cylinder(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);
int collide_hole_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

void install_hole_collision();

}  // namespace ftskill::sim
