#!/bin/sh
# The seed's experiments (seed 000 §4.3, Tables I-III) in the simulated cell with the firmware core
# in the loop, printed beside the seed's numbers. docs/experiments.md explains every run.
#   ports/linux/sim/seed_experiments.sh FTSKILL OUT_DIR [MONTE_CARLO_N]
# Writes OUT_DIR/*.json, OUT_DIR/*.log (candump captures), OUT_DIR/plots/*/ (PNG). Exit status 1
# when any insertion failed, 2 on bad usage.
set -u
if [ $# -lt 2 ]; then echo "usage: $0 FTSKILL OUT_DIR [MONTE_CARLO_N]" >&2; exit 2; fi
FT=$1; OUT=$2; MC=${3:-500}
HERE=$(dirname "$0")
mkdir -p "$OUT/plots" || exit 2
run() {  # name, then ftskill sim arguments
  name=$1; shift
  echo "== ftskill sim $* (-> $OUT/$name.json)" >&2
  capture="--capture $OUT/$name.log"
  [ "$name" = monte_carlo ] && capture=""   # 500 insertions would be about 60 MB of candump log
  # shellcheck disable=SC2086
  "$FT" sim "$@" --json "$OUT/$name.json" $capture --plots "$OUT/plots/$name" --quiet > "$OUT/$name.txt" 2>&1
  tail -2 "$OUT/$name.txt" >&2
}
run square_acq_on    --peg square --kb acq --learning on
run square_gvn_on    --peg square --kb gvn --learning on
run square_acq_off   --peg square --kb acq --learning off
run radiused_acq_on  --peg radiused-square --kb acq --learning on
run radiused_acq_off --peg radiused-square --kb acq --learning off
run circle_acq_on    --peg circle --kb acq --learning on
run circle_acq_off   --peg circle --kb acq --learning off
# Table III the seed's way: the ACQ-PKB acquired on the square, flashed into the board (--kb FILE).
run radiused_sqkb_on  --peg radiused-square --kb "$OUT/square_acq_on.json" --learning on
run radiused_sqkb_off --peg radiused-square --kb "$OUT/square_acq_on.json" --learning off
run circle_sqkb_on    --peg circle --kb "$OUT/square_acq_on.json" --learning on
run circle_sqkb_off   --peg circle --kb "$OUT/square_acq_on.json" --learning off
run chamferless_acq_on  --peg square --chamfer none --kb acq --learning on
run chamferless_acq_off --peg square --chamfer none --kb acq --learning off
if [ "$MC" -gt 0 ]; then
  run monte_carlo --peg square --kb acq --learning off --monte-carlo "$MC" --seed 1 --max-offset 1.5,1.5,1.5
fi
/usr/bin/python3 "$HERE/seed_tables.py" "$OUT"
