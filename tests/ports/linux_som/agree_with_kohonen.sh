#!/bin/sh
# `ftskill som train` against R kohonen (som(), mode "online"; Debian r-cran-kohonen): the same
# data, the same two-phase schedule (alpha -> 0, radius -> 1, SOM_PAK's), the same initial
# weights, for each lattice and neighbourhood below and SEEDS seeds each. Both maps are measured by
# the same code (`ftskill som eval` on the .cod each wrote), so the comparison is of the training
# alone. Pass: the mean quantization error within QE_TOL (relative) and the mean topographic error
# within TE_TOL (absolute) of kohonen's; docs/som.md, "Agreement with R kohonen", says why these.
#   agree_with_kohonen.sh FTSKILL WORKDIR [SEEDS]
set -eu
ftskill=$1
work=$2
seeds=${3:-4}
here=$(dirname "$0")
if ! Rscript -e 'library(kohonen)' >/dev/null 2>&1; then
  echo "SKIP: R or the kohonen package is missing (Debian r-cran-kohonen; cmake/apt-packages.txt)"
  exit 0
fi
mkdir -p "$work"
data=$work/agree.csv
python3 "$here/make_data.py" "$data" --classes 8 --runs 5 --samples 30 --seed 11 --centre-seed 3000 --fullscale-fractions
n=$(($(wc -l < "$data") - 1))
width=12
height=9
order_epochs=2
tune_epochs=10
order_steps=$((order_epochs * n))
tune_steps=$((tune_epochs * n))
status=0
for case in "rect bubble rectangular" "hexa bubble hexagonal" "rect gaussian rectangular" "hexa gaussian hexagonal"; do
  set -- $case
  topo=$1 nb=$2 rtopo=$3
  ours_qe="" ours_te="" r_qe="" r_te=""
  seed=1
  while [ $seed -le "$seeds" ]; do
    init=$work/init_${topo}_${nb}_$seed.cod
    # The initial weights: uniform between each component's extremes in the data.
    python3 - "$data" "$init" "$topo" "$width" "$height" "$nb" "$seed" <<'PYEOF'
import csv, random, sys
data, out, topo, w, h, nb, seed = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6], int(sys.argv[7])
rows = [[float(r[k]) for k in ("fx", "fy", "fz", "mx", "my", "mz")] for r in csv.DictReader(open(data))]
lo = [min(r[k] for r in rows) for k in range(6)]
hi = [max(r[k] for r in rows) for k in range(6)]
rng = random.Random(seed)
with open(out, "w") as f:
    f.write("6 %s %d %d %s\n" % (topo, w, h, nb))
    for _ in range(w * h):
        # On the 1/16384 grid, so both start from exactly the same weights.
        f.write(" ".join("%.9g" % (round(rng.uniform(lo[k], hi[k]) * 16384) / 16384) for k in range(6)) + "\n")
PYEOF
    "$ftskill" som train --data "$data" --size ${width}x$height --topology $topo --neighbourhood $nb --init-map "$init" \
      --order $order_steps,0.05,6 --tune $tune_steps,0.02,2 --scale none --seed $seed --out "$work/ours.cod" > /dev/null
    cat > "$work/agree.R" <<REOF
suppressMessages(library(kohonen))
d <- as.matrix(read.csv("$data")[, c("fx", "fy", "fz", "mx", "my", "mz")])
init <- as.matrix(read.table("$init", skip = 1))
colnames(init) <- colnames(d)
g <- somgrid($width, $height, "$rtopo", neighbourhood.fct = "$nb")
# kohonen's own lattices are not SOM_PAK's: its rectangular distance is the maximum norm (a bubble
# is a square) and its hexagonal grid shifts the other rows. Train it on SOM_PAK's lattice, ours:
# Euclidean distances, odd rows (from 0) shifted half a unit right, rows sqrt(3)/2 apart.
sompak_distances <- function(grid, toroidal = FALSE) {
  x <- rep(0:($width - 1), $height)
  y <- rep(0:($height - 1), each = $width)
  if ("$topo" == "hexa") x <- x + 0.5 * (y %% 2)
  if ("$topo" == "hexa") y <- y * sqrt(3) / 2
  as.matrix(dist(cbind(x, y)))
}
assignInNamespace("unit.distances", sompak_distances, ns = "kohonen")
set.seed($seed)
a <- som(d, grid = g, rlen = $order_epochs, alpha = c(0.05, 0), radius = c(6, 1), init = init, mode = "online", keep.data = FALSE)
b <- som(d, grid = g, rlen = $tune_epochs, alpha = c(0.02, 0), radius = c(2, 1), init = a\$codes[[1]], mode = "online", keep.data = FALSE)
cat("6 $topo $width $height $nb\n", file = "$work/r.cod")
write.table(format(b\$codes[[1]], digits = 9), "$work/r.cod", append = TRUE, row.names = FALSE, col.names = FALSE, quote = FALSE)
REOF
    Rscript "$work/agree.R"
    o=$("$ftskill" som eval --map "$work/ours.cod" --data "$data" | sed -n 's/quantization error \([0-9.]*\) full scales, topographic error \([0-9.]*\)/\1 \2/p')
    r=$("$ftskill" som eval --map "$work/r.cod" --data "$data" | sed -n 's/quantization error \([0-9.]*\) full scales, topographic error \([0-9.]*\)/\1 \2/p')
    ours_qe="$ours_qe ${o% *}" ours_te="$ours_te ${o#* }" r_qe="$r_qe ${r% *}" r_te="$r_te ${r#* }"
    seed=$((seed + 1))
  done
  python3 - "$topo $nb" "$ours_qe" "$ours_te" "$r_qe" "$r_te" <<'PYEOF' || status=1
import sys
name = sys.argv[1]
oq, ot, rq, rt = ([float(v) for v in a.split()] for a in sys.argv[2:6])
mean = lambda v: sum(v) / len(v)
# Bubble: the two are one algorithm run with two sample orders (kohonen draws with replacement
# from R's generator; we shuffle each pass): 2 % and 0.02, about twice kohonen's own spread over
# seeds. Gaussian: the integer map also drops the sub-LSB moves of the gaussian's far tail (a
# slightly truncated gaussian: lower quantization error, more topographic error), measured at
# 2 % and 0.04 here: 4 % and 0.06.
QE_TOL, TE_TOL = (0.02, 0.02) if "bubble" in name else (0.04, 0.06)
dq = abs(mean(oq) - mean(rq)) / mean(rq)
dt = abs(mean(ot) - mean(rt))
ok = dq <= QE_TOL and dt <= TE_TOL
print("%-14s QE ours %.5f (%.5f-%.5f) kohonen %.5f (%.5f-%.5f) diff %.1f %% (<= %.0f %%); "
      "TE ours %.4f (%.4f-%.4f) kohonen %.4f (%.4f-%.4f) diff %.4f (<= %.2f) %s" % (name, mean(oq), min(oq), max(oq),
      mean(rq), min(rq), max(rq), 100 * dq, 100 * QE_TOL, mean(ot), min(ot), max(ot), mean(rt), min(rt), max(rt), dt,
      TE_TOL, "ok" if ok else "FAIL"))
sys.exit(0 if ok else 1)
PYEOF
done
exit $status
