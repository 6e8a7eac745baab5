#!/bin/sh
# Benchmark of `ftskill capture` on every capture format it reads beside python-can, tshark and,
# when given, the program before this change, in one run on the same capture (bench_capture.py
# says what each tool does; docs/performance.md, "Capture analysis"):
#   bench_capture.sh FTSKILL [INSERTIONS=450] [WORKDIR=/tmp/ftskill-bench-capture] [MIN_RATIO=0] [PREVIOUS]
exec /usr/bin/python3 "$(dirname "$0")/bench_capture.py" "$@"
