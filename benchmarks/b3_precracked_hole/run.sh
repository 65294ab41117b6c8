#!/usr/bin/env bash
# Runs B3: models A, B, C (hole at h = 5, 10, 15 mm; top traction 22, 26, 28 MPa).
#   benchmarks/b3_precracked_hole/run.sh               (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/b3_precracked_hole/run.sh
# Each model writes results/model_<x>/ (fields, damage maps, summary.json) and
# results/model_<x>.log; results/runs.csv lists the exit status and wall time.
set -u
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${PDFE:-$here/../../build/pdfe}
out=$here/results
mkdir -p "$out"

csv=$out/runs.csv
echo "case,status,seconds" > "$csv"
for model in a b c; do
  case=model_$model
  echo "B3 $case"
  start=$(date +%s.%N)
  "$pdfe" "$here/b3_$case.prm" --output "$out/$case" > "$out/$case.log" 2>&1
  status=$?
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  [ $status -ne 0 ] && tail -n 1 "$out/$case.log"
  echo "$case,$status,$seconds" >> "$csv"
done
