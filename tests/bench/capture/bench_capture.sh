#!/bin/sh
# Benchmark of `ftskill capture` against the tools an engineer would otherwise use, in one run on
# the same capture (docs/performance.md, "Capture analysis"):
#   1. python-can 4.1 (Debian, /usr/bin/python3): CanutilsLogReader only reads the file
#   2. tshark 4.0 field export (-T fields -e frame.time_epoch -e can.id -e data.data) of the same log
#   3. ftskill capture FILE --json: read, decode every frame through the DBC, E2E checks, rebuild insertions
#
#   bench_capture.sh FTSKILL [INSERTIONS=450] [WORKDIR=/tmp/ftskill-bench-capture] [MIN_RATIO=0]
# 450 insertions are about 1.02 M frames (45 MB). Prints one line per tool and the ratio; exits 1
# when MIN_RATIO > 0 and ftskill is not at least that many times faster than python-can.
set -eu
FTSKILL=$1
INSERTIONS=${2:-450}
WORK=${3:-/tmp/ftskill-bench-capture}
MIN_RATIO=${4:-0}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../../.." && pwd)
PY=/usr/bin/python3
mkdir -p "$WORK"
LOG=$WORK/bench_${INSERTIONS}.log
if [ ! -s "$LOG" ]; then
  $PY "$ROOT/tests/data/capture/gen_session.py" --insertions "$INSERTIONS" --fail-every 7 --seed 42 --out "$LOG"
fi
FRAMES=$(wc -l < "$LOG")
BYTES=$(wc -c < "$LOG")
now() { $PY -c 'import time; print("%.6f" % time.monotonic())'; }

t0=$(now)
$PY -c '
import sys, can
n = 0
for m in can.CanutilsLogReader(sys.argv[1]):
    n += 1
print(n)' "$LOG" > "$WORK/python_can.count"
t1=$(now)
if command -v tshark > /dev/null 2>&1; then
  tshark -r "$LOG" -T fields -e frame.time_epoch -e can.id -e data.data > "$WORK/tshark.txt" 2> /dev/null
  t2=$(now)
  TSHARK_LINES=$(wc -l < "$WORK/tshark.txt")
else
  t2=$t1
  TSHARK_LINES=0
fi
set +e
"$FTSKILL" capture "$LOG" --quiet --no-progress --json "$WORK/report.json"
rc=$?
set -e
t3=$(now)
if [ $rc -gt 1 ]; then
  echo "ftskill capture failed with exit status $rc" >&2
  exit 2
fi
$PY - "$t0" "$t1" "$t2" "$t3" "$FRAMES" "$BYTES" "$(cat "$WORK/python_can.count")" "$TSHARK_LINES" "$WORK/report.json" "$MIN_RATIO" <<'PYEOF'
import json, sys
t0, t1, t2, t3 = map(float, sys.argv[1:5])
frames, size, pc_count, ts_lines = int(sys.argv[5]), int(sys.argv[6]), int(sys.argv[7]), int(sys.argv[8])
rep = json.load(open(sys.argv[9]))
min_ratio = float(sys.argv[10])
pc, ts, ft = t1 - t0, t2 - t1, t3 - t2
print("capture: %d frames, %.1f MB, %d insertions" % (frames, size / 1e6, len(rep["insertions"])))
print("%-44s %8.3f s %10.0f frames/s  (%d frames)" % ("python-can CanutilsLogReader (read only)", pc, frames / pc, pc_count))
if ts_lines:
    print("%-44s %8.3f s %10.0f frames/s  (%d lines)" % ("tshark -T fields (time, id, data)", ts, frames / ts, ts_lines))
print("%-44s %8.3f s %10.0f frames/s  (%d frames)" % ("ftskill capture --json (decode + rebuild)", ft, frames / ft, rep["frames"]["total"]))
ratio = pc / ft
print("ftskill capture vs python-can read: %.1fx faster%s" % (ratio, ("; vs tshark: %.1fx" % (ts / ft)) if ts_lines else ""))
assert pc_count == frames == rep["frames"]["total"], "the tools disagree on the frame count"
if min_ratio > 0 and ratio < min_ratio:
    print("below the goal of %.1fx" % min_ratio)
    sys.exit(1)
PYEOF
