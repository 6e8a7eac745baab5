#!/usr/bin/env bash
# The main job: builds the host program and runs the seeds' experiments: seed 000 §4.3 (Tables I,
# II, III, the chamferless case and a Monte-Carlo run) in the simulated cell on the built-in
# scenes, with the firmware core in the loop, and seed 003 §4 (the planar peg's contact states on
# the self-organizing map, Fig. 6), and prints each table beside the seed's.
# Writes JSON, candump captures and PNG plots into out/experiments (docs/experiments.md).
# Installs what it needs first. FTSKILL_MONTE_CARLO=N sets the Monte-Carlo size (default 500, the
# goal of docs/experiments.md: at least 99 % of 500 random offsets; 0 leaves it out).
set -euo pipefail
cd "$(dirname "$0")"
bash cmake/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)" --target ftskill
mkdir -p out
# Exit status 1 of the experiments means an insertion failed: report it, do not hide it.
status=0
ports/linux/sim/seed_experiments.sh build/host/bin/ftskill out/experiments "${FTSKILL_MONTE_CARLO:-500}" || status=$?
ports/linux/som/seed_experiments.sh build/host/bin/ftskill out/experiments || status=$?
echo "main-job: results in out/experiments (JSON, captures, plots/)"
if [ "$status" -ne 0 ]; then
  echo "main-job: some insertions failed (see the tables above and docs/experiments.md)"
fi
exit "$status"
