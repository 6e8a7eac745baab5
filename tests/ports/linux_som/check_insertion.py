#!/usr/bin/env python3
"""Checks seed 003's insertion-error experiment (ports/linux/som/insertion_errors.py's table.json)
against the goals docs/som.md states for this cell: at least 90 % of the held-out runs named right
in both experiments, no held-out run of a trained class flagged unknown, and every run of the error
classes the map can tell apart (an offset along the other axis, a rotation error, a part without its
chamfer, an offset beyond the chamfer) flagged in at least 95 % of their runs. Usage: check_insertion.py TABLE"""
import json
import sys

t = json.load(open(sys.argv[1]))
problems = []
for name in ("positive", "both"):
    e = t[name]
    if e["accuracy_by_run"] < 0.90:
        problems.append("%s: by run %.1f %% below 90 %%" % (name, 100 * e["accuracy_by_run"]))
    if e["false_alarms"] != 0:
        problems.append("%s: %d held-out runs of trained classes flagged unknown" % (name, e["false_alarms"]))
for novel in ("offset +7 mm", "offset 3 mm along x", "rotation 4 deg", "no chamfer, +2 mm"):
    v = t["both"]["untrained"][novel]
    if v["runs"] == 0 or v["flagged"] < 0.95 * v["runs"]:
        problems.append("%s: flagged %d of %d runs" % (novel, v["flagged"], v["runs"]))
for p in problems:
    print("check_insertion: " + p)
print("check_insertion: %s" % ("ok" if not problems else "%d problems" % len(problems)))
sys.exit(1 if problems else 0)
