#!/usr/bin/env python3
"""Writes a rules file with one edit, for the `ftskill quality` CLI tests (cli.quality.*).

    edit_rules.py FTSKILL OUT SYSTEM KIND ...
      SYSTEM term INPUT GRADE A B C   a term's breakpoints (INPUT 0 or 1)
      SYSTEM row ROW "G1 G2 G3 G4 G5" one row of the rule table (ROW 0..4, the first input's grade)
Starts from the default table (`ftskill quality --write-rules`), so the test says only what it changes.
"""
import json
import subprocess
import sys

ftskill, out, system, kind = sys.argv[1:5]
subprocess.run([ftskill, "quality", "--write-rules", out], check=True)
with open(out) as f:
    rules = json.load(f)
s = rules["systems"][system]
if kind == "term":
    inp, grade, a, b, c = sys.argv[5:10]
    s["inputs"][int(inp)]["terms"][grade] = [float(a), float(b), float(c)]
elif kind == "row":
    s["rules"]["table"][int(sys.argv[5])] = sys.argv[6]
else:
    sys.exit("unknown edit " + kind)
rules["revision"] = 2
with open(out, "w") as f:
    json.dump(rules, f, indent=2)
