#!/usr/bin/env python3
"""Deterministic synthetic data for `ftskill skill`: a square block (40 mm, grasped at the centre of
its top face) seated into the corner of a box, right side against the right wall, bottom on the floor.

  make_demo.py samples --out CSV [--seed N] [--per-secf N] [--static-only]
      labelled F/T samples fx,fy,fz,mx,my,mz,secf: the operator holds each SECF with varied contact
      force (2-12 N a contact); half of them sliding (friction 0.2-0.4 of the normal force in the
      contact plane), unless --static-only (friction up to 0.05: the seed's static training data)
  make_demo.py demo --out CSV --sequence A|B [--seed N] [--truth JSON]
      a demonstration log t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz at 40 Hz from a scripted path with a
      human's imperfections: tremor, a speed change, an oscillation between two SECFs, an accidental
      contact that persists (cut by the event rule) and one that does not (dropped by the 0.1 s filter).
      --truth writes the intended SECF sequence and the unit directions of each segment.

Contact model (tool frame: x right, y back, z up; block z in [-h, 0]): each contact is a point on
a face, an edge or a vertex with a normal reaction force n F plus friction, and adds p x f to the
moment. Sensor noise 0.08 N and 0.003 N m.
"""
import argparse
import json
import math
import random

A = 0.020  # half width, m
H = 0.040  # height, m
NAMES = ["no-contact", "bottom", "right-front-edge", "right-side", "right-bottom", "right-front-bottom",
         "right-back-edge", "right-back-bottom", "bottom-right-edge", "bottom-left-edge", "bottom-front-edge",
         "bottom-back-edge", "back-side", "back-bottom"]

FLOOR = (0.0, 0.0, 1.0)   # the floor pushes up
RWALL = (-1.0, 0.0, 0.0)  # the right wall pushes left
BWALL = (0.0, -1.0, 0.0)  # the back wall pushes to the front


def face_bottom(r):
    return (r.uniform(-0.25, 0.25) * A, r.uniform(-0.25, 0.25) * A, -H), FLOOR


def face_right(r):
    return (A, r.uniform(-0.25, 0.25) * A, -H * r.uniform(0.35, 0.65)), RWALL


def face_back(r):
    return (r.uniform(-0.25, 0.25) * A, A, -H * r.uniform(0.35, 0.65)), BWALL


def edge_vertical(x, y):
    return lambda r: ((x, y, -H * r.uniform(0.2, 0.9)), RWALL)


def edge_bottom(x, y):
    def f(r):
        px = x if x is not None else r.uniform(-0.6, 0.6) * A
        py = y if y is not None else r.uniform(-0.6, 0.6) * A
        return (px, py, -H), FLOOR
    return f


CONTACTS = {
    "no-contact": [],
    "bottom": [face_bottom],
    "right-front-edge": [edge_vertical(A, -A)],
    "right-side": [face_right],
    "right-bottom": [face_bottom, face_right],
    "right-front-bottom": [face_bottom, edge_vertical(A, -A)],
    "right-back-edge": [edge_vertical(A, A)],
    "right-back-bottom": [face_bottom, edge_vertical(A, A)],
    "bottom-right-edge": [edge_bottom(A, None)],
    "bottom-left-edge": [edge_bottom(-A, None)],
    "bottom-front-edge": [edge_bottom(None, -A)],
    "bottom-back-edge": [edge_bottom(None, A)],
    "back-side": [face_back],
    "back-bottom": [face_bottom, face_back],
}


def cross(p, f):
    return (p[1] * f[2] - p[2] * f[1], p[2] * f[0] - p[0] * f[2], p[0] * f[1] - p[1] * f[0])


def tangent_basis(n):
    t1 = (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0)
    d = sum(a * b for a, b in zip(t1, n))
    t1 = tuple(a - d * b for a, b in zip(t1, n))
    l = math.sqrt(sum(a * a for a in t1))
    t1 = tuple(a / l for a in t1)
    t2 = cross(n, t1)
    return t1, t2


def rotate_z(v, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def wrench(r, secf, force, mu, slide_dir=None, yaw_deg=0.0, tilt_deg=4.0):
    """The tool-frame wrench of one sample: per contact a normal force `force` (N), friction mu,
    sliding opposite slide_dir (tool frame) or in a random direction; normals tilted up to tilt_deg."""
    f = [0.0, 0.0, 0.0]
    m = [0.0, 0.0, 0.0]
    for contact in CONTACTS[secf]:
        p, n = contact(r)
        n = rotate_z(n, -yaw_deg)
        t1, t2 = tangent_basis(n)
        tilt = math.radians(r.uniform(0, tilt_deg))
        phi = r.uniform(0, 2 * math.pi)
        n = tuple(math.cos(tilt) * a + math.sin(tilt) * (math.cos(phi) * b + math.sin(phi) * c)
                  for a, b, c in zip(n, t1, t2))
        mag = force * r.uniform(0.7, 1.3)
        if slide_dir is not None:
            d = sum(a * b for a, b in zip(slide_dir, n))
            tang = tuple(a - d * b for a, b in zip(slide_dir, n))
            l = math.sqrt(sum(a * a for a in tang))
            tang = tuple(-a / l for a in tang) if l > 1e-9 else (0.0, 0.0, 0.0)
        else:
            psi = r.uniform(0, 2 * math.pi)
            tang = tuple(math.cos(psi) * b + math.sin(psi) * c for b, c in zip(t1, t2))
        fc = tuple(mag * a + mu * mag * b for a, b in zip(n, tang))
        mc = cross(p, fc)
        for i in range(3):
            f[i] += fc[i]
            m[i] += mc[i]
    return [f[i] + r.gauss(0, 0.08) for i in range(3)] + [m[i] + r.gauss(0, 0.003) for i in range(3)]


def samples(args):
    r = random.Random(args.seed)
    with open(args.out, "w") as out:
        out.write("fx,fy,fz,mx,my,mz,secf\n")
        for secf in NAMES:
            for k in range(args.per_secf):
                sliding = not args.static_only and k % 2 == 1
                mu = r.uniform(0.2, 0.4) if sliding else r.uniform(0.0, 0.05)
                w = wrench(r, secf, r.uniform(2.0, 12.0), mu)
                out.write(",".join("%.4f" % v for v in w) + "," + secf + "\n")


# A script: (duration s, translation mm/s, rotation deg/s, [(start offset s, duration s, SECF) ...]).
# The first SECF of each phase lasts the whole phase unless an interval overrides it.
SEQUENCES = {
    "A": {
        "start": (0.0, 0.0, 60.0, 0.0, 0.0, 8.0),
        "phases": [
            (2.0, (10.0, 0.0, -3.0), (0, 0, 0), "no-contact", [(1.0, 0.05, "bottom")]),
            # the speed change: half speed, same direction; an accidental contact that persists
            (4.0, (5.0, 0.0, -1.5), (0, 0, 0), "no-contact", [(1.0, 0.30, "bottom")]),
            (3.0, (0.0, 0.0, 0.0), (0, 0, -8.0 / 3.0), "right-front-edge", []),
            (3.0, (0.0, 0.0, -8.0), (0, 0, 0), "right-side", []),
            # the oscillation between right bottom and right side, then the goal
            (1.2, (0.0, 0.0, 0.0), (0, 0, 0), "right-bottom",
             [(0.3, 0.25, "right-side"), (0.65, 0.05, "right-side"), (0.8, 0.15, "right-side")]),
        ],
        "truth": [("no-contact", (0.958, 0.0, -0.287), (0, 0, 0)),
                  ("right-front-edge", (0, 0, 0), (0, 0, -1)),
                  ("right-side", (0, 0, -1), (0, 0, 0)),
                  ("right-bottom", None, None)],
    },
    "B": {
        "start": (0.0, 0.0, 60.0, 0.0, 0.0, 8.0),
        "phases": [
            (3.0, (2.0, 0.0, -10.0), (0, 0, 0), "no-contact", [(1.5, 0.05, "right-side")]),
            (1.5, (10.0, 0.0, 0.0), (0, 0, 0), "bottom", [(0.5, 0.25, "bottom-right-edge")]),
            (2.0, (5.0, 0.0, 0.0), (0, 0, 0), "bottom", []),
            (3.0, (0.0, 0.0, 0.0), (0, 0, -8.0 / 3.0), "right-front-bottom", []),
            (1.2, (0.0, 0.0, 0.0), (0, 0, 0), "right-bottom", []),
        ],
        "truth": [("no-contact", (0.196, 0.0, -0.981), (0, 0, 0)),
                  ("bottom", (1, 0, 0), (0, 0, 0)),
                  ("right-front-bottom", (0, 0, 0), (0, 0, -1)),
                  ("right-bottom", None, None)],
    },
}


def demo(args):
    r = random.Random(args.seed)
    seq = SEQUENCES[args.sequence]
    pose = list(seq["start"])
    dt = 1.0 / 40.0
    t = 0.0
    tremor_phase = r.uniform(0, 2 * math.pi)
    force = 6.0
    rows = []
    for duration, v, w, secf, intervals in seq["phases"]:
        n = int(round(duration / dt))
        for k in range(n):
            local = k * dt
            state = secf
            for start, length, other in intervals:
                if start <= local < start + length:
                    state = other
            # tremor: 7 Hz, 0.15 mm and 0.05 deg, plus white noise
            tr = 0.15 * math.sin(2 * math.pi * 7.0 * t + tremor_phase) + r.gauss(0, 0.03)
            logged = [pose[0] + tr, pose[1] + r.gauss(0, 0.03), pose[2] + 0.5 * tr,
                      pose[3] + r.gauss(0, 0.02), pose[4] + r.gauss(0, 0.02), pose[5] + r.gauss(0, 0.05)]
            force = min(10.0, max(3.0, force + r.gauss(0, 0.3)))
            speed = math.sqrt(sum(c * c for c in v))
            slide = None
            if speed > 0:
                slide = rotate_z(tuple(c / speed for c in v), -pose[5])
            mu = r.uniform(0.2, 0.4) if slide is not None else r.uniform(0.0, 0.05)
            wr = wrench(r, state, force, mu, slide, yaw_deg=0.0) if state != "no-contact" else \
                [r.gauss(0, 0.08) for _ in range(3)] + [r.gauss(0, 0.003) for _ in range(3)]
            rows.append([t] + logged + wr)
            for i in range(3):
                pose[i] += v[i] * dt
                pose[3 + i] += w[i] * dt
            t += dt
    with open(args.out, "w") as out:
        out.write("t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz\n")
        for row in rows:
            out.write("%.4f," % row[0] + ",".join("%.4f" % c for c in row[1:]) + "\n")
    if args.truth:
        with open(args.truth, "w") as out:
            json.dump([{"secf": s, "direction": d, "rotation": rot} for s, d, rot in seq["truth"]], out, indent=1)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    s = sub.add_parser("samples")
    s.add_argument("--out", required=True)
    s.add_argument("--seed", type=int, default=1)
    s.add_argument("--per-secf", type=int, default=200)
    s.add_argument("--static-only", action="store_true")
    d = sub.add_parser("demo")
    d.add_argument("--out", required=True)
    d.add_argument("--sequence", choices=["A", "B"], default="A")
    d.add_argument("--seed", type=int, default=1)
    d.add_argument("--truth")
    args = p.parse_args()
    samples(args) if args.what == "samples" else demo(args)


if __name__ == "__main__":
    main()
