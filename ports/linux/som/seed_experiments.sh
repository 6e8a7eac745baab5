#!/bin/sh
# Seed 003's experiments that the simulation reproduces, printed beside the seed's statements
# (docs/som.md): §4, the contact states p1-p6 of the planar peg, Fig. 6 (a)-(e) ("The planar
# peg"): each case makes its training and held-out samples (`ftskill som planar-states`, seeded),
# trains a 22 x 15 hexagonal map, labels it from the training samples and evaluates the held-out
# ones; and §5-§6, insertion errors in the square-peg cell ("Insertion errors",
# insertion_errors.py: straight guarded descents with `ftskill sim --descent-data`).
#   ports/linux/som/seed_experiments.sh FTSKILL OUT_DIR
# Writes OUT_DIR/planar/ (CASE-{train,test}.csv, CASE.json the map, CASE-eval.json, table.json) and
# OUT_DIR/insertion/; exit 2 on bad usage, 1 when a step fails.
set -eu
if [ $# -lt 2 ]; then echo "usage: $0 FTSKILL OUT_DIR" >&2; exit 2; fi
FT=$1; OUT=$2/planar
HERE=$(dirname "$0")
mkdir -p "$OUT"
# The scaling: 20 N, the largest contact force; 0.3 N m, the largest moment of a 20 N force across
# the peg at the sensor's 30 mm less a margin, so that no moment clips and a vertical force's moment
# at the peg's half-width (0.2 N m) is not lost beside it; the angle by its largest value (15 deg).
case_run() {  # name, states, then planar-states options
  name=$1; states=$2; shift 2
  "$FT" som planar-states --out "$OUT/$name-train.csv" --states "$states" --samples 300 --seed 1 "$@" >/dev/null
  "$FT" som planar-states --out "$OUT/$name-test.csv" --states "$states" --samples 100 --seed 2 "$@" >/dev/null
  "$FT" som train --data "$OUT/$name-train.csv" --size 22x15 --topology hexa --order 2000,0.05,10 \
    --tune 20000,0.02,3 --seed 1 --scale fullscale --force-full-scale 20 --torque-full-scale 0.3 \
    --out "$OUT/$name.json" >/dev/null
  "$FT" som label --map "$OUT/$name.json" --data "$OUT/$name-train.csv" >/dev/null
  "$FT" som eval --map "$OUT/$name.json" --data "$OUT/$name-test.csv" --json "$OUT/$name-eval.json" >/dev/null
}
echo "== seed 003 section 4: the planar peg's contact states (-> $OUT)" >&2
case_run a p1-p3 --no-angle
case_run b p1-p4
case_run c p1-p6
case_run d p1-p4 --no-angle
case_run e p1-p6 --no-angle
/usr/bin/python3 "$HERE/planar_table.py" "$OUT"
echo "== seed 003 sections 5-6: insertion errors in the square-peg cell (-> $2/insertion)" >&2
/usr/bin/python3 "$HERE/insertion_errors.py" "$FT" "$2"
