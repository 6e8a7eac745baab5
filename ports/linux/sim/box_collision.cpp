// ports/linux/sim/box_collision.cpp — separating axis + face clipping (see box_collision.hpp).
#include "sim/box_collision.hpp"

#include <cmath>
#include <cstring>

namespace ftskill::sim {
namespace {

struct V3 {
  mjtNum x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(mjtNum s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
mjtNum dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
mjtNum norm(V3 a) { return std::sqrt(dot(a, a)); }

struct Box {
  V3 c;
  V3 axis[3];  // columns of the rotation: the box's local axes in world
  mjtNum h[3];
};

Box make_box(const mjtNum p[3], const mjtNum r[9], const mjtNum h[3]) {
  Box b;
  b.c = {p[0], p[1], p[2]};
  for (int i = 0; i < 3; ++i) {
    b.axis[i] = {r[i], r[3 + i], r[6 + i]};
    b.h[i] = h[i];
  }
  return b;
}

mjtNum radius(const Box& b, V3 n) {
  return b.h[0] * std::fabs(dot(b.axis[0], n)) + b.h[1] * std::fabs(dot(b.axis[1], n)) +
         b.h[2] * std::fabs(dot(b.axis[2], n));
}

void fill_frame(mjContact& c, V3 n) {
  c.frame[0] = n.x;
  c.frame[1] = n.y;
  c.frame[2] = n.z;
  // A tangent perpendicular to n, from the world axis least aligned with it.
  V3 a = std::fabs(n.x) < 0.6 ? V3{1, 0, 0} : (std::fabs(n.y) < 0.6 ? V3{0, 1, 0} : V3{0, 0, 1});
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

// Clip polygon `in` (count n) against plane dot(u, p) <= lim; result into out; returns count.
int clip(const V3* in, int n, V3 u, mjtNum lim, V3* out) {
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const V3 a = in[i], b = in[(i + 1) % n];
    const mjtNum da = dot(u, a) - lim, db = dot(u, b) - lim;
    if (da <= 0) out[k++] = a;
    if ((da <= 0) != (db <= 0)) {
      const mjtNum t = da / (da - db);
      out[k++] = a + t * (b - a);
    }
  }
  return k;
}

// Face contact: reference box r's face with outward normal n_ref (its axis ref_axis), incident
// box i. normal_12 is the contact normal in the caller's geom1 -> geom2 direction.
int face_contacts(const Box& r, int ref_axis, V3 n_ref, const Box& in, mjtNum margin, V3 normal_12, mjContact* con,
                  int max_contacts) {
  const V3 face_c = r.c + r.h[ref_axis] * n_ref;
  const int u_i = (ref_axis + 1) % 3, v_i = (ref_axis + 2) % 3;
  const V3 u = r.axis[u_i], v = r.axis[v_i];
  // Incident face: most anti-parallel to n_ref.
  int best = 0;
  mjtNum best_dot = 0;
  for (int j = 0; j < 3; ++j) {
    const mjtNum dj = dot(in.axis[j], n_ref);
    if (std::fabs(dj) > std::fabs(best_dot)) {
      best = j;
      best_dot = dj;
    }
  }
  const V3 inc_n = (best_dot > 0 ? -1.0 : 1.0) * in.axis[best];
  const V3 inc_c = in.c + in.h[best] * inc_n;
  const V3 p = in.axis[(best + 1) % 3], q = in.axis[(best + 2) % 3];
  const mjtNum hp = in.h[(best + 1) % 3], hq = in.h[(best + 2) % 3];
  V3 poly_a[16], poly_b[16];
  poly_a[0] = inc_c + hp * p + hq * q;
  poly_a[1] = inc_c - hp * p + hq * q;
  poly_a[2] = inc_c - hp * p - hq * q;
  poly_a[3] = inc_c + hp * p - hq * q;
  int n = 4;
  const mjtNum cu = dot(u, face_c), cv = dot(v, face_c);
  n = clip(poly_a, n, u, cu + r.h[u_i], poly_b);
  n = clip(poly_b, n, -1.0 * u, -(cu - r.h[u_i]), poly_a);
  n = clip(poly_a, n, v, cv + r.h[v_i], poly_b);
  n = clip(poly_b, n, -1.0 * v, -(cv - r.h[v_i]), poly_a);
  int k = 0;
  for (int i = 0; i < n && k < max_contacts; ++i) {
    const mjtNum sep = dot(n_ref, poly_a[i] - face_c);
    if (sep > margin) continue;
    mjContact& c = con[k++];
    const V3 pos = poly_a[i] - (0.5 * sep) * n_ref;
    c.pos[0] = pos.x;
    c.pos[1] = pos.y;
    c.pos[2] = pos.z;
    c.dist = sep;
    fill_frame(c, normal_12);
  }
  return k;
}

}  // namespace

int collide_boxes(const mjtNum pa[3], const mjtNum ra[9], const mjtNum ha[3], const mjtNum pb[3], const mjtNum rb[9],
                  const mjtNum hb[3], mjtNum margin, mjContact* con, int max_contacts) {
  const Box a = make_box(pa, ra, ha), b = make_box(pb, rb, hb);
  const V3 d = b.c - a.c;
  // Best face axis of a, of b, and best edge axis, by separation (largest = least penetration).
  mjtNum best_sep[3] = {-1e30, -1e30, -1e30};
  int best_idx[3] = {-1, -1, -1};
  V3 best_axis[3] = {};
  auto test = [&](V3 axis, int kind, int idx) {
    const mjtNum len = norm(axis);
    if (len < 1e-9) return true;  // parallel edges: the face axes cover it
    axis = (1.0 / len) * axis;
    const mjtNum s = std::fabs(dot(d, axis)) - radius(a, axis) - radius(b, axis);
    if (s > margin) return false;
    if (s > best_sep[kind]) {
      best_sep[kind] = s;
      best_idx[kind] = idx;
      best_axis[kind] = dot(d, axis) < 0 ? -1.0 * axis : axis;  // from a to b
    }
    return true;
  };
  for (int i = 0; i < 3; ++i) {
    if (!test(a.axis[i], 0, i)) return 0;
  }
  for (int i = 0; i < 3; ++i) {
    if (!test(b.axis[i], 1, i)) return 0;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!test(cross(a.axis[i], b.axis[j]), 2, 3 * i + j)) return 0;
    }
  }
  // Prefer faces of a, then faces of b, then edges, unless the later one separates clearly more.
  auto clearly_more = [](mjtNum later, mjtNum earlier) { return later > 0.95 * earlier + 1e-6; };
  int kind = 0;
  if (clearly_more(best_sep[1], best_sep[0])) kind = 1;
  if (best_idx[2] >= 0 && clearly_more(best_sep[2], best_sep[kind])) kind = 2;
  const V3 n = best_axis[kind];
  if (kind == 0) return face_contacts(a, best_idx[0], n, b, margin, n, con, max_contacts);
  if (kind == 1) return face_contacts(b, best_idx[1], -1.0 * n, a, margin, n, con, max_contacts);
  // Edge-edge: the supporting edge of a along +n and of b along -n, closest points.
  const int ia = best_idx[2] / 3, jb = best_idx[2] % 3;
  V3 ea = a.c, eb = b.c;
  for (int k = 0; k < 3; ++k) {
    if (k != ia) ea = ea + (dot(a.axis[k], n) > 0 ? a.h[k] : -a.h[k]) * a.axis[k];
    if (k != jb) eb = eb + (dot(b.axis[k], n) < 0 ? b.h[k] : -b.h[k]) * b.axis[k];
  }
  const V3 ua = a.axis[ia], ub = b.axis[jb];
  const V3 w = ea - eb;
  const mjtNum uab = dot(ua, ub), denom = 1.0 - uab * uab;
  mjtNum sa = 0, sb = 0;
  if (denom > 1e-12) {
    sa = (uab * dot(ub, w) - dot(ua, w)) / denom;
    sb = (dot(ub, w) - uab * dot(ua, w)) / denom;
  }
  sa = std::fmax(-a.h[ia], std::fmin(a.h[ia], sa));
  sb = std::fmax(-b.h[jb], std::fmin(b.h[jb], sb));
  const V3 qa = ea + sa * ua, qb = eb + sb * ub;
  const V3 pos = 0.5 * (qa + qb);
  mjContact& c = con[0];
  c.pos[0] = pos.x;
  c.pos[1] = pos.y;
  c.pos[2] = pos.z;
  c.dist = best_sep[2];
  fill_frame(c, n);
  return max_contacts > 0 ? 1 : 0;
}

int collide_box_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  return collide_boxes(d->geom_xpos + 3 * g1, d->geom_xmat + 9 * g1, m->geom_size + 3 * g1, d->geom_xpos + 3 * g2,
                       d->geom_xmat + 9 * g2, m->geom_size + 3 * g2, margin, con, 8);
}

namespace {

mjfCollision g_mujoco_cylinder_box = nullptr;

// Separating-axis rejection of the cylinder against the box before MuJoCo's general convex test:
// on the box's face axes, the cylinder's axis and their cross products, with the cylinder's exact
// support radius along each (r * sqrt(1 - (a.L)^2) + h * |a.L|). Only rejects; never adds contacts.
int collide_cylinder_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const mjtNum* cs = m->geom_size + 3 * g1;
  const mjtNum* r1 = d->geom_xmat + 9 * g1;
  const V3 axis_c = {r1[2], r1[5], r1[8]};
  const V3 centre_c = {d->geom_xpos[3 * g1], d->geom_xpos[3 * g1 + 1], d->geom_xpos[3 * g1 + 2]};
  const Box b = make_box(d->geom_xpos + 3 * g2, d->geom_xmat + 9 * g2, m->geom_size + 3 * g2);
  const V3 dist = b.c - centre_c;
  auto separated = [&](V3 axis) {
    const mjtNum len = norm(axis);
    if (len < 1e-9) return false;
    axis = (1.0 / len) * axis;
    const mjtNum ca = std::fabs(dot(axis_c, axis));
    const mjtNum rc = cs[0] * std::sqrt(std::fmax(0.0, 1.0 - ca * ca)) + cs[1] * ca;
    return std::fabs(dot(dist, axis)) - rc - radius(b, axis) > margin;
  };
  if (separated(axis_c)) return 0;
  for (int i = 0; i < 3; ++i) {
    if (separated(b.axis[i])) return 0;
  }
  for (int i = 0; i < 3; ++i) {
    if (separated(cross(axis_c, b.axis[i]))) return 0;
  }
  return g_mujoco_cylinder_box(m, d, con, g1, g2, margin);
}

}  // namespace

void install_box_collision() {
  if (g_mujoco_cylinder_box == nullptr) g_mujoco_cylinder_box = mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_BOX];
  mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = collide_box_box;
  mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_BOX] = collide_cylinder_box;
}

}  // namespace ftskill::sim
