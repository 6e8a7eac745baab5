// ports/linux/sim/box_collision.cpp — separating axis + face clipping (see box_collision.hpp).
#include "sim/box_collision.hpp"

#include "sim/collision_math.hpp"
#include "sim/cylinder_collision.hpp"

#include <cmath>
#include <cstring>

namespace ftskill::sim {
namespace {

using namespace collision;  // the vector kit of collision_math.hpp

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
    collision::set_contact(c, poly_a[i] - (0.5 * sep) * n_ref, sep, normal_12);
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
  if (max_contacts < 1) return 0;
  collision::set_contact(con[0], 0.5 * (qa + qb), best_sep[2], n);
  return 1;
}

int collide_box_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  return collide_boxes(d->geom_xpos + 3 * g1, d->geom_xmat + 9 * g1, m->geom_size + 3 * g1, d->geom_xpos + 3 * g2,
                       d->geom_xmat + 9 * g2, m->geom_size + 3 * g2, margin, con, 8);
}

void install_box_collision() {
  mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = collide_box_box;
  mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_BOX] = collide_cylinder_box;
}

}  // namespace ftskill::sim
