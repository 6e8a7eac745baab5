// ports/linux/sim/cylinder_collision.cpp — separating axis + feature clipping for a cylinder
// against a box (see cylinder_collision.hpp).
#include "sim/cylinder_collision.hpp"

#include <cmath>
#include <utility>

#include "sim/collision_math.hpp"

namespace ftskill::sim {
namespace {

using namespace collision;  // the vector kit of collision_math.hpp

struct V2 {
  mjtNum x, y;
};

constexpr int kRimSamples = 8;
constexpr int kRegionPoints = kRimSamples + 8 + 4;  // samples, two crossings per quad edge, corners
static_assert(kRegionPoints == kCylinderBoxMaxContacts, "one contact per candidate point at most");
constexpr mjtNum kS45 = 0.70710678118654752440;
constexpr V2 kRim[kRimSamples] = {{1, 0}, {kS45, kS45}, {0, 1}, {-kS45, kS45}, {-1, 0}, {-kS45, -kS45}, {0, -1}, {kS45, -kS45}};

// A unit vector perpendicular to the unit vector n.
V3 perpendicular(V3 n) {
  const V3 a = std::fabs(n.x) < 0.6 ? V3{1, 0, 0} : (std::fabs(n.y) < 0.6 ? V3{0, 1, 0} : V3{0, 0, 1});
  const V3 t = cross(n, a);
  return (1.0 / norm(t)) * t;
}

// The points that bound (unit disk) ∩ (convex quad q, corners in order, either orientation): the
// rim samples inside q, the crossings of q's edges with the circle, q's corners inside the disk.
// Returns how many (at most kRegionPoints); none when the two do not meet.
int disk_quad_points(const V2 q[4], V2 out[kRegionPoints]) {
  const mjtNum turn = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[1].y - q[0].y) * (q[2].x - q[0].x);
  const mjtNum orient = turn >= 0 ? 1.0 : -1.0;
  int n = 0;
  auto add = [&](V2 p) {  // a crossing or corner that coincides with a kept point adds nothing
    for (int j = 0; j < n; ++j) {
      if (std::fabs(out[j].x - p.x) < 1e-9 && std::fabs(out[j].y - p.y) < 1e-9) return;
    }
    out[n++] = p;
  };
  for (const V2& s : kRim) {
    bool inside = true;
    for (int i = 0; i < 4 && inside; ++i) {
      const V2 a = q[i], b = q[(i + 1) % 4];
      inside = orient * ((b.x - a.x) * (s.y - a.y) - (b.y - a.y) * (s.x - a.x)) >= 0;
    }
    if (inside) out[n++] = s;
  }
  for (int i = 0; i < 4; ++i) {
    const V2 p = q[i], e = {q[(i + 1) % 4].x - p.x, q[(i + 1) % 4].y - p.y};
    const mjtNum aa = e.x * e.x + e.y * e.y;
    if (aa < 1e-24) continue;
    const mjtNum bb = p.x * e.x + p.y * e.y, cc = p.x * p.x + p.y * p.y - 1.0;
    const mjtNum disc = bb * bb - aa * cc;
    if (disc < 0) continue;
    const mjtNum root = std::sqrt(disc);
    const mjtNum t[2] = {(-bb - root) / aa, (-bb + root) / aa};
    for (int j = 0; j < (root > 0 ? 2 : 1); ++j) {
      if (t[j] >= 0 && t[j] < 1) add({p.x + t[j] * e.x, p.y + t[j] * e.y});
    }
  }
  for (int i = 0; i < 4; ++i) {
    if (q[i].x * q[i].x + q[i].y * q[i].y <= 1.0) add(q[i]);
  }
  return n;
}

struct Cylinder {
  V3 c, a;  // centre, unit axis
  mjtNum r, h;
};

// Box face contact: face i of b with outward normal f = -n (n from the cylinder to the box).
int face_contacts(const Cylinder& cy, const Box& b, int i, V3 n, mjtNum margin, mjContact* con, int max_contacts) {
  const V3 f = -1.0 * n;
  const V3 fc = b.c + b.h[i] * f;
  const V3 p = b.axis[(i + 1) % 3], q = b.axis[(i + 2) % 3];
  const mjtNum hp = b.h[(i + 1) % 3], hq = b.h[(i + 2) % 3];
  const mjtNum an = dot(cy.a, n);
  V3 toward = n - an * cy.a;  // the cross-section's direction towards the face
  const mjtNum lt = norm(toward);
  toward = lt < 1e-9 ? perpendicular(cy.a) : (1.0 / lt) * toward;
  int k = 0;
  auto emit = [&](V3 on_cylinder) {
    const mjtNum dist = dot(on_cylinder - fc, f);
    if (dist > margin || k >= max_contacts) return;
    set_contact(con[k++], on_cylinder - (0.5 * dist) * f, dist, n);
  };
  if (std::fabs(an) >= 0.5) {
    // The near cap against the face: the face's rectangle mapped into the cap's unit disk (the
    // cap projected along f is an ellipse x = c2 + alpha A + beta B in face coordinates).
    const V3 cc = cy.c + (an > 0 ? cy.h : -cy.h) * cy.a;
    const V3 e1 = toward, e2 = cross(cy.a, e1);
    const V3 rel = cc - fc;
    const V2 c2 = {dot(rel, p), dot(rel, q)};
    const V2 ea = {cy.r * dot(e1, p), cy.r * dot(e1, q)}, eb = {cy.r * dot(e2, p), cy.r * dot(e2, q)};
    const mjtNum det = ea.x * eb.y - ea.y * eb.x;  // r^2 |an|, >= r^2 / 2
    const V2 corners[4] = {{hp, hq}, {-hp, hq}, {-hp, -hq}, {hp, -hq}};
    V2 quad[4];
    for (int j = 0; j < 4; ++j) {
      const V2 d = {corners[j].x - c2.x, corners[j].y - c2.y};
      quad[j] = {(d.x * eb.y - d.y * eb.x) / det, (ea.x * d.y - ea.y * d.x) / det};
    }
    V2 pts[kRegionPoints];
    const int np = disk_quad_points(quad, pts);
    for (int j = 0; j < np; ++j) emit(cc + cy.r * (pts[j].x * e1 + pts[j].y * e2));
    return k;
  }
  // The side line nearest the face, clipped to the face's rectangle (Liang-Barsky).
  const V3 p0 = cy.c + cy.r * toward - cy.h * cy.a;
  const V3 seg = (2.0 * cy.h) * cy.a;
  mjtNum t0 = 0, t1 = 1;
  const V3 dirs[2] = {p, q};
  const mjtNum lims[2] = {hp, hq};
  for (int j = 0; j < 2; ++j) {
    const mjtNum s0 = dot(p0 - fc, dirs[j]), ds = dot(seg, dirs[j]);
    if (std::fabs(ds) < 1e-15) {
      if (std::fabs(s0) > lims[j]) return 0;
      continue;
    }
    mjtNum ta = (-lims[j] - s0) / ds, tb = (lims[j] - s0) / ds;
    if (ta > tb) std::swap(ta, tb);
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  if (t0 > t1) return 0;
  emit(p0 + t0 * seg);
  if (t1 > t0) emit(p0 + t1 * seg);
  return k;
}

// Cap contact: the box's face most anti-parallel to the cap (normal n = the cap's outward normal,
// from the cylinder to the box) clipped to the cap's disk.
int cap_contacts(const Cylinder& cy, const Box& b, V3 n, mjtNum margin, mjContact* con, int max_contacts) {
  const V3 cc = cy.c + cy.h * n;
  const V3 e1 = perpendicular(n), e2 = cross(n, e1);
  int best = 0;
  for (int j = 1; j < 3; ++j) {
    if (std::fabs(dot(b.axis[j], n)) > std::fabs(dot(b.axis[best], n))) best = j;
  }
  const V3 g = (dot(b.axis[best], n) > 0 ? -1.0 : 1.0) * b.axis[best];  // the face's outward normal
  const V3 gc = b.c + b.h[best] * g;
  const V3 p = b.axis[(best + 1) % 3], q = b.axis[(best + 2) % 3];
  const mjtNum hp = b.h[(best + 1) % 3], hq = b.h[(best + 2) % 3];
  const V3 corners[4] = {gc + hp * p + hq * q, gc - hp * p + hq * q, gc - hp * p - hq * q, gc + hp * p - hq * q};
  V2 quad[4];
  for (int j = 0; j < 4; ++j) {
    const V3 d = corners[j] - cc;
    quad[j] = {dot(d, e1) / cy.r, dot(d, e2) / cy.r};
  }
  V2 pts[kRegionPoints];
  const int np = disk_quad_points(quad, pts);
  const mjtNum ng = dot(n, g);  // <= -1/sqrt(3)
  int k = 0;
  for (int j = 0; j < np && k < max_contacts; ++j) {
    const V3 on_cap = cc + cy.r * (pts[j].x * e1 + pts[j].y * e2);
    const mjtNum dist = dot(gc - on_cap, g) / ng;  // along n from the cap to the box's face
    if (dist > margin) continue;
    set_contact(con[k++], on_cap + (0.5 * dist) * n, dist, n);
  }
  return k;
}

// x limited to [-lim, lim] (std::fmax is a library call here).
mjtNum clamp(mjtNum x, mjtNum lim) { return x < -lim ? -lim : (x > lim ? lim : x); }

// The box's vertex furthest along -n.
V3 support_vertex(const Box& b, V3 n) {
  V3 v = b.c;
  for (int k = 0; k < 3; ++k) v = v + (dot(b.axis[k], n) > 0 ? -b.h[k] : b.h[k]) * b.axis[k];
  return v;
}

}  // namespace

[[gnu::noinline]] int collide_cylinder_and_box(const mjtNum pc[3], const mjtNum rc[9], mjtNum radius_c, mjtNum half_length,
                             const mjtNum pb[3], const mjtNum rb[9], const mjtNum hb[3], mjtNum margin, mjContact* con,
                             int max_contacts) {
  const Cylinder cy = {{pc[0], pc[1], pc[2]}, {rc[2], rc[5], rc[8]}, radius_c, half_length};
  const V3 d = {pb[0] - pc[0], pb[1] - pc[1], pb[2] - pc[2]};
  // Best box face axis, the cylinder axis, and the best side-edge or side-vertex axis.
  mjtNum best_sep[3] = {-1e30, -1e30, -1e30};
  int best_idx[3] = {-1, -1, -1};
  V3 best_axis[3] = {};
  auto keep = [&](mjtNum s, V3 axis, mjtNum along, int kind, int idx) {
    if (s > best_sep[kind]) {
      best_sep[kind] = s;
      best_idx[kind] = idx;
      best_axis[kind] = along < 0 ? -1.0 * axis : axis;  // from the cylinder to the box
    }
  };
  auto cylinder_support = [&](V3 unit) {
    const mjtNum ca = std::fabs(dot(cy.a, unit));
    const mjtNum sin2 = 1.0 - ca * ca;
    return cy.r * std::sqrt(sin2 > 0 ? sin2 : 0.0) + cy.h * ca;
  };
  if (cylinder_box_apart_radially(pc, rc, radius_c, pb, rb, hb, margin)) return 0;
  // Then the box's own face axes.
  for (int i = 0; i < 3; ++i) {
    const V3 u = {rb[i], rb[3 + i], rb[6 + i]};
    const mjtNum along = dot(d, u);
    const mjtNum s = std::fabs(along) - cylinder_support(u) - hb[i];
    if (s > margin) return 0;
    keep(s, u, along, 0, i);
  }
  const Box b = make_box(pb, rb, hb);
  auto test = [&](V3 axis, int kind, int idx) {
    const mjtNum len = norm(axis);
    if (len < 1e-9) return true;  // degenerate direction: other axes cover it
    axis = (1.0 / len) * axis;
    const mjtNum along = dot(d, axis);
    const mjtNum s = std::fabs(along) - cylinder_support(axis) - radius(b, axis);
    if (s > margin) return false;
    keep(s, axis, along, kind, idx);
    return true;
  };
  if (!test(cy.a, 1, 0)) return 0;
  for (int i = 0; i < 3; ++i) {
    if (!test(cross(cy.a, b.axis[i]), 2, i)) return 0;
  }
  for (int v = 0; v < 8; ++v) {
    V3 vertex = b.c;
    for (int k = 0; k < 3; ++k) vertex = vertex + (((v >> k) & 1) ? b.h[k] : -b.h[k]) * b.axis[k];
    const V3 w = vertex - cy.c;
    if (!test(w - dot(w, cy.a) * cy.a, 2, 3 + v)) return 0;
  }
  if (max_contacts < 1) return 0;
  // Prefer faces of the box, then the cap, then edges, unless the later one separates clearly more.
  auto clearly_more = [](mjtNum later, mjtNum earlier) { return later > 0.95 * earlier + 1e-6; };
  int kind = 0;
  if (clearly_more(best_sep[1], best_sep[0])) kind = 1;
  if (best_idx[2] >= 0 && clearly_more(best_sep[2], best_sep[kind])) kind = 2;
  const V3 n = best_axis[kind];
  if (kind == 0) return face_contacts(cy, b, best_idx[0], n, margin, con, max_contacts);
  if (kind == 1) return cap_contacts(cy, b, n, margin, con, max_contacts);
  const V3 side = cy.c + cy.r * n;  // n is perpendicular to the axis for every kind-2 direction
  if (best_idx[2] < 3) {
    // Side against the box's edge along axis i nearest the cylinder: closest points of the lines.
    const int i = best_idx[2];
    const V3 ub = b.axis[i];
    V3 eb = support_vertex(b, n);
    eb = eb - dot(eb - b.c, ub) * ub;  // the edge's midpoint
    const V3 w = side - eb;
    const mjtNum uab = dot(cy.a, ub), denom = 1.0 - uab * uab;
    mjtNum sa = 0, sb = 0;
    if (denom > 1e-12) {
      sa = (uab * dot(ub, w) - dot(cy.a, w)) / denom;
      sb = (dot(ub, w) - uab * dot(cy.a, w)) / denom;
    }
    sa = clamp(sa, cy.h);
    sb = clamp(sb, b.h[i]);
    set_contact(con[0], 0.5 * ((side + sa * cy.a) + (eb + sb * ub)), best_sep[2], n);
    return 1;
  }
  // Side against the box's vertex nearest the cylinder.
  const V3 v = support_vertex(b, n);
  const mjtNum s = clamp(dot(v - cy.c, cy.a), cy.h);
  set_contact(con[0], 0.5 * (v + side + s * cy.a), best_sep[2], n);
  return 1;
}

int collide_cylinder_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const mjtNum* size = m->geom_size + 3 * g1;
  if (cylinder_box_apart_radially(d->geom_xpos + 3 * g1, d->geom_xmat + 9 * g1, size[0], d->geom_xpos + 3 * g2,
                                  d->geom_xmat + 9 * g2, m->geom_size + 3 * g2, margin)) {
    return 0;
  }
  return collide_cylinder_and_box(d->geom_xpos + 3 * g1, d->geom_xmat + 9 * g1, size[0], size[1],
                                  d->geom_xpos + 3 * g2, d->geom_xmat + 9 * g2, m->geom_size + 3 * g2, margin, con,
                                  kCylinderBoxMaxContacts);
}

}  // namespace ftskill::sim
