// ports/linux/sim/collision_math.hpp — the small vector kit shared by our narrow phases
// (box_collision.cpp, cylinder_collision.cpp). Header-only, no state, doubles (mjtNum).
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>

namespace ftskill::sim::collision {

struct V3 {
  mjtNum x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(mjtNum s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline mjtNum dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline mjtNum norm(V3 a) { return std::sqrt(dot(a, a)); }

// An oriented box: centre, its local axes in world (the columns of the row-major rotation), half sizes.
struct Box {
  V3 c;
  V3 axis[3];
  mjtNum h[3];
};

inline Box make_box(const mjtNum p[3], const mjtNum r[9], const mjtNum h[3]) {
  Box b;
  b.c = {p[0], p[1], p[2]};
  for (int i = 0; i < 3; ++i) {
    b.axis[i] = {r[i], r[3 + i], r[6 + i]};
    b.h[i] = h[i];
  }
  return b;
}

// Half the box's extent along the unit direction n.
inline mjtNum radius(const Box& b, V3 n) {
  return b.h[0] * std::fabs(dot(b.axis[0], n)) + b.h[1] * std::fabs(dot(b.axis[1], n)) +
         b.h[2] * std::fabs(dot(b.axis[2], n));
}

// Writes pos, dist and the contact frame (normal n first, then two tangents; orthonormal).
inline void set_contact(mjContact& c, V3 pos, mjtNum dist, V3 n) {
  c.pos[0] = pos.x;
  c.pos[1] = pos.y;
  c.pos[2] = pos.z;
  c.dist = dist;
  c.frame[0] = n.x;
  c.frame[1] = n.y;
  c.frame[2] = n.z;
  // A tangent perpendicular to n, from the world axis least aligned with it.
  const V3 a = std::fabs(n.x) < 0.6 ? V3{1, 0, 0} : (std::fabs(n.y) < 0.6 ? V3{0, 1, 0} : V3{0, 0, 1});
  V3 t1 = cross(n, a);
  t1 = (1.0 / norm(t1)) * t1;
  const V3 t2 = cross(n, t1);
  c.frame[3] = t1.x;
  c.frame[4] = t1.y;
  c.frame[5] = t1.z;
  c.frame[6] = t2.x;
  c.frame[7] = t2.y;
  c.frame[8] = t2.z;
}

}  // namespace ftskill::sim::collision
