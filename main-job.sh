#!/usr/bin/env bash
# The main job: builds the host program and runs the firmware core in the host port on the
# simulated clock, printing the board console. Installs what it needs first.
# (Later issues grow this into the simulated assembly session on the built-in scene.)
set -euo pipefail
cd "$(dirname "$0")"
bash cmake/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)" --target ftskill
mkdir -p out
./build/host/bin/ftskill run --clock sim --duration 5 --quiet --json out/run.json
echo "main-job: counters written to out/run.json"
