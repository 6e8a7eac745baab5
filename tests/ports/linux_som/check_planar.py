#!/usr/bin/env python3
"""Checks the planar peg's Fig. 6 table (ports/linux/som/planar_table.py's table.json) against the
seed's lesson: with F/T only, p1/p4', p1'/p4, p2/p5' and p2'/p5 overlap (at least 25 % of one
state's samples take the other's label); fed the peg's angle as well, none of them overlaps (below
the table's 10 %); p1-p3 with F/T only are told apart at 85 % or better. Usage: check_planar.py TABLE"""
import json
import sys

SEED_PAIRS = [("p1", "p4'"), ("p1'", "p4"), ("p2", "p5'"), ("p2'", "p5")]
t = json.load(open(sys.argv[1]))
problems = []


def share(case, a, b):
    for x, y, s in t[case]["overlaps"]:
        if {x, y} == {a, b}:
            return s
    return 0.0


for a, b in SEED_PAIRS:
    if share("e", a, b) < 0.25:
        problems.append("F/T only (e): %s/%s overlap %.0f %%, expected at least 25 %%" % (a, b, 100 * share("e", a, b)))
    if share("c", a, b) > 0:
        problems.append("F/T + angle (c): %s/%s still overlap %.0f %%" % (a, b, 100 * share("c", a, b)))
if t["a"]["accuracy"] < 0.85:
    problems.append("p1-p3 F/T (a): accuracy %.1f %% below 85 %%" % (100 * t["a"]["accuracy"]))
for p in problems:
    print("check_planar: " + p)
print("check_planar: %s" % ("ok" if not problems else "%d problems" % len(problems)))
sys.exit(1 if problems else 0)
