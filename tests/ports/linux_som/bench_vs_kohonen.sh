#!/bin/sh
# Host training speed of `ftskill som train` against R kohonen (som(), mode "online"), side by
# side in one run, on the same data, map and step count: 22 x 15 rect, bubble, 6 inputs, one phase
# alpha 0.05 -> 0, radius 10 -> 1. R's figure is (time of EPOCHS + 1 epochs - time of 1 epoch) /
# (EPOCHS x samples), which removes R's start-up and data conversion; ours is the training loop
# alone (the tool prints it). Each figure is the best of three runs, so that a moment of load on a
# shared machine does not decide the ratio. Prints both, and the ratio; exits 1 when the ratio is
# below GOAL.
#   bench_vs_kohonen.sh FTSKILL WORKDIR [EPOCHS] [GOAL]
set -eu
ftskill=$1
work=$2
epochs=${3:-20}
goal=${4:-3}
here=$(dirname "$0")
mkdir -p "$work"
if ! Rscript -e 'library(kohonen)' >/dev/null 2>&1; then
  echo "SKIP: R or the kohonen package is missing (Debian r-cran-kohonen)"
  exit 0
fi
python3 "$here/make_data.py" "$work/bench.csv" --classes 6 --runs 40 --samples 50 --fullscale-fractions
samples=$(($(wc -l < "$work/bench.csv") - 1))
steps=$((epochs * samples))
cat > "$work/bench.R" <<REOF
suppressMessages(library(kohonen))
d <- as.matrix(read.csv("$work/bench.csv")[, 1:6])
g <- somgrid(22, 15, "rectangular", neighbourhood.fct = "bubble")
set.seed(1)
init <- d[sample(nrow(d), 330), ]
run <- function(e) system.time(som(d, grid = g, rlen = e, alpha = c(0.05, 0), radius = c(10, 1),
                                   init = init, mode = "online", keep.data = FALSE))[["elapsed"]]
best <- Inf
for (k in 1:3) best <- min(best, (run($epochs + 1) - run(1)) * 1e6 / ($epochs * nrow(d)))
cat(sprintf("%.3f\n", best))
REOF
r_us=$(Rscript "$work/bench.R")
our_us=
for k in 1 2 3; do
  us=$("$ftskill" som train --data "$work/bench.csv" --size 22x15 --topology rect --neighbourhood bubble \
    --order "$steps,0.05,10" --tune 0,0.02,1 --scale none --seed 1 --out "$work/bench.json" |
    sed -n 's/.*(\([0-9.]*\) us a step).*/\1/p')
  our_us=$(python3 -c "print(min(float(x) for x in '$our_us $us'.split()))")
done
ratio=$(python3 -c "print('%.2f' % ($r_us / $our_us))")
echo "steps $steps (22 x 15 x 6, bubble, $samples samples)"
echo "R kohonen   $r_us us a step"
echo "ftskill som $our_us us a step"
echo "ratio $ratio (goal >= $goal)"
python3 -c "import sys; sys.exit(0 if $ratio >= $goal else 1)"
