#!/usr/bin/env python3
"""Synthetic F/T samples for the `ftskill som` tests: CLASSES contact states, each a centre in N
and N m (forces within +-30 N, moments within +-1.5 N m), RUNS runs a class with a per-run offset
(jitter) and per-sample noise, written as CSV fx,fy,fz,mx,my,mz,label,run.

  make_data.py OUT.csv [--classes 6] [--runs 4] [--samples 50] [--seed 1] [--dat OUT.dat]
               [--no-labels] [--fullscale-fractions]

--fullscale-fractions writes the values divided by 40 N and 2 N m (for --scale none and R)."""
import argparse
import random

p = argparse.ArgumentParser()
p.add_argument("out")
p.add_argument("--classes", type=int, default=6)
p.add_argument("--runs", type=int, default=4)
p.add_argument("--samples", type=int, default=50)
p.add_argument("--seed", type=int, default=1)
p.add_argument("--centre-seed", type=int, default=1000)
p.add_argument("--dat")
p.add_argument("--no-labels", action="store_true")
p.add_argument("--fullscale-fractions", action="store_true")
a = p.parse_args()

centres = random.Random(a.centre_seed)
rng = random.Random(a.seed)
scale = [40.0] * 3 + [2.0] * 3
cls = []
for c in range(a.classes):
    cls.append([centres.uniform(-30, 30) for _ in range(3)] + [centres.uniform(-1.5, 1.5) for _ in range(3)])
rows = []
for c, centre in enumerate(cls):
    for r in range(a.runs):
        jitter = [rng.gauss(0, 0.02 * s) for s in scale]
        for _ in range(a.samples):
            v = [centre[k] + jitter[k] + rng.gauss(0, 0.03 * scale[k]) for k in range(6)]
            if a.fullscale_fractions:
                v = [max(-1.0, min(0.99996, v[k] / scale[k])) for k in range(6)]
            rows.append((v, "s%d" % (c + 1), "%d_%d" % (c + 1, r)))
with open(a.out, "w") as f:
    f.write("fx,fy,fz,mx,my,mz" + ("" if a.no_labels else ",label,run") + "\n")
    for v, label, run in rows:
        f.write(",".join("%.6f" % x for x in v) + ("" if a.no_labels else ",%s,%s" % (label, run)) + "\n")
if a.dat:
    with open(a.dat, "w") as f:
        f.write("6\n")
        for v, label, _ in rows:
            f.write(" ".join("%.6f" % x for x in v) + " " + label + "\n")
