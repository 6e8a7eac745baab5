#!/usr/bin/env python3
"""Checks a learned skill file against the generator's intended graph: the paths' SECF sequences in
order (primary first) and each node's translation and rotation direction within a tolerance.
  check_skill.py SKILL TRUTH_A.json TRUTH_B.json [--tolerance 0.08]"""
import json
import sys

skill = json.load(open(sys.argv[1]))
truths = [json.load(open(f)) for f in sys.argv[2:4]]
tol = float(sys.argv[5]) if len(sys.argv) > 5 else 0.08
assert len(skill["paths"]) == len(truths), "paths: %d, expected %d" % (len(skill["paths"]), len(truths))
for path, truth in zip(skill["paths"], truths):
    want = [t["secf"] for t in truth]
    assert path["sequence"] == want, "sequence %s, expected %s" % (path["sequence"], want)
    for node, t in zip(path["nodes"], truth):
        for key in ("direction", "rotation"):
            err = max(abs(a - b) for a, b in zip(node[key], t[key]))
            assert err <= tol, "%s %s %s, expected %s" % (node["secf"], key, node[key], t[key])
print("skill matches the intended graph: %d paths" % len(truths))
