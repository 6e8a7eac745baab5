#!/usr/bin/env python3
"""Seed 003 section 4 (Fig. 6 a-e) from the planar peg's runs of seed_experiments.sh, beside the
seed's statements: accuracy by state on held-out samples, and the pairs of states that overlap (at
least OVERLAP of one state's samples get the other's label). Writes DIR/table.json with the same
figures ({"a": {"accuracy": 0.92, "by_state": {...}, "overlaps": [["p1", "p3", 0.17], ...]}, ...}).
Usage: planar_table.py DIR"""
import json
import os
import sys

OVERLAP = 0.10
CASES = [  # name, Fig. 6 panel, states, inputs, what the seed says
    ("a", "(a)", 3, "F/T", "all properly classified"),
    ("b", "(b)", 4, "F/T + angle", "only small overlaps at the edges"),
    ("c", "(c)", 6, "F/T + angle", "all separated, small overlaps at the edges"),
    ("d", "(d)", 4, "F/T", "p1'/p4 and p1/p4' overlap"),
    ("e", "(e)", 6, "F/T", "p1'/p4, p1/p4', p2/p5', p2'/p5 and p6/p6' overlap"),
]


def names(n):
    return [f"p{i}{m}" for i in range(1, n + 1) for m in ("", "'")]


def overlaps(conf, states):
    pairs = []
    for i, a in enumerate(states):
        for b in states[i + 1:]:
            na = sum(conf.get(a, {}).values()) or 1
            nb = sum(conf.get(b, {}).values()) or 1
            share = max(conf.get(a, {}).get(b, 0) / na, conf.get(b, {}).get(a, 0) / nb)
            if share >= OVERLAP:
                pairs.append((a, b, share))
    return pairs


def main():
    out = sys.argv[1]
    results = {}
    for name, *_ in CASES:
        with open(os.path.join(out, f"{name}-eval.json")) as f:
            results[name] = json.load(f)
    table = {}
    print("\nSeed 003 section 4, Fig. 6: the contact states of the planar peg, a 22 x 15 hexagonal map, 300")
    print("training and 100 held-out samples a state; a pair overlaps when at least %d %% of one's held-out"
          % round(OVERLAP * 100))
    print("samples take the other's label")
    for name, panel, n, inputs, seed in CASES:
        r = results[name]
        pairs = overlaps(r["confusion"], names(n))
        by_state = {}
        for s in names(n):
            row = r["confusion"].get(s, {})
            by_state[s] = row.get(s, 0) / (sum(row.values()) or 1)
        table[name] = {"panel": panel, "inputs": inputs, "accuracy": r["accuracy_by_sample"], "by_state": by_state,
                       "overlaps": [[a, b, round(x, 4)] for a, b, x in pairs]}
        print("%s p1-p%d, %s: accuracy %.1f %%" % (panel, n, inputs, 100 * r["accuracy_by_sample"]))
        print("    overlap here: %s" % (", ".join("%s/%s %d %%" % (a, b, round(100 * x)) for a, b, x in pairs) or "none"))
        print("    the seed:     %s" % seed)
    print("\naccuracy by state (held-out samples), %")
    print("%-6s" % "state" + "".join("%7s" % p for _, p, *_ in CASES))
    for s in names(6):
        row = "%-6s" % s
        for name, *_ in CASES:
            v = table[name]["by_state"].get(s)
            row += "%7s" % ("-" if v is None else "%.0f" % (100 * v))
        print(row)
    with open(os.path.join(out, "table.json"), "w") as f:
        json.dump(table, f, indent=1, sort_keys=True)

if __name__ == "__main__":
    main()
