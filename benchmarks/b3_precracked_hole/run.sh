#!/usr/bin/env bash
# Runs B3: models A, B, C (hole at h = 5, 10, 15 mm; top traction 22, 26, 28 MPa).
#   benchmarks/b3_precracked_hole/run.sh               (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/b3_precracked_hole/run.sh
# Each model writes results/model_<x>/ (fields, damage maps, summary.json) and
# results/model_<x>.log; results/runs.csv lists the exit status and wall time.
set -u
source "$(dirname "$0")/../run_case.sh"

csv=$out/runs.csv
echo "case,status,seconds" > "$csv"
for model in a b c; do
  case=model_$model
  echo "B3 $case"
  run_case "$case" "$here/b3_$case.prm"
  echo "$case,$status,$seconds" >> "$csv"
done
