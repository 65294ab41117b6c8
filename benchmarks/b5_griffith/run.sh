#!/usr/bin/env bash
# Runs B5: two mesh densities (100 x 100 and 200 x 200 cells) x m = 3, 4, 5.
#   benchmarks/b5_griffith/run.sh                      (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/b5_griffith/run.sh
# Each case writes results/n<cells>_m<m>/ (fields, damage maps, summary.json) and
# results/n<cells>_m<m>.log; results/runs.csv lists the exit status and wall time.
set -u
source "$(dirname "$0")/../run_case.sh"

csv=$out/runs.csv
echo "case,cells,m,status,seconds" > "$csv"
for cells in 100 200; do
  for m in 3 4 5; do
    case=n${cells}_m$m
    echo "B5 $case"
    run_case "$case" "$here/b5_$cells.prm" --set "Peridynamics/Horizon factor=$m"
    echo "$case,$cells,$m,$status,$seconds" >> "$csv"
  done
done
