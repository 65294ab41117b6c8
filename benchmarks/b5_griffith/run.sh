#!/usr/bin/env bash
# Runs B5: two mesh densities (100 x 100 and 200 x 200 cells) x m = 3, 4, 5.
#   benchmarks/b5_griffith/run.sh                      (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/b5_griffith/run.sh
# Each case writes results/n<cells>_m<m>/ (fields, damage maps, summary.json) and
# results/n<cells>_m<m>.log; results/runs.csv lists the exit status and wall time.
set -u
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${PDFE:-$here/../../build/pdfe}
out=$here/results
mkdir -p "$out"

csv=$out/runs.csv
echo "case,cells,m,status,seconds" > "$csv"
for cells in 100 200; do
  for m in 3 4 5; do
    case=n${cells}_m$m
    echo "B5 $case"
    start=$(date +%s.%N)
    "$pdfe" "$here/b5_$cells.prm" --set "Peridynamics/Horizon factor=$m" \
      --output "$out/$case" > "$out/$case.log" 2>&1
    status=$?
    seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
    [ $status -ne 0 ] && tail -n 1 "$out/$case.log"
    echo "$case,$cells,$m,$status,$seconds" >> "$csv"
  done
done
