#!/usr/bin/env python3
"""Writes a copy of a som CSV with a t_ms column: each sample's place in its run at 1 kHz plus
SHIFT ms (a process that comes late). Usage: shift_times.py IN OUT SHIFT_MS"""
import csv
import sys

src, dst, shift = sys.argv[1], sys.argv[2], float(sys.argv[3])
seen = {}
with open(src) as f, open(dst, "w", newline="") as g:
    r = csv.DictReader(f)
    w = csv.DictWriter(g, fieldnames=r.fieldnames + ["t_ms"], lineterminator="\n")
    w.writeheader()
    for row in r:
        k = seen.get(row.get("run", ""), 0)
        seen[row.get("run", "")] = k + 1
        row["t_ms"] = "%g" % (k + shift)
        w.writerow(row)
