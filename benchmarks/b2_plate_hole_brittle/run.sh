#!/usr/bin/env bash
# Runs B2: the four B1 mesh schemes x protocol (once | steps) x m = 2, 3.
#   benchmarks/b2_plate_hole_brittle/run.sh            (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/b2_plate_hole_brittle/run.sh
# Each case writes results/<case>/ (fields, damage maps, summary.json) and
# results/<case>.log; results/runs.csv lists the exit status and wall time.
# Case names: <scheme>_<protocol>_m<m>, e.g. locally_refined_steps_m3.
# m = 2 on the structured schemes (locally refined, oriented) is a mechanism with
# Huang's kernel: pdfe rejects it at once (exit status 2, see B1's README).
set -u
source "$(dirname "$0")/../run_case.sh"

csv=$out/runs.csv
echo "case,scheme,protocol,m,status,seconds" > "$csv"
for scheme in locally_refined oriented irregular_sparse irregular_dense; do
  for protocol in once steps; do
    for m in 2 3; do
      case=${scheme}_${protocol}_m${m}
      echo "B2 $case"
      run_case "$case" "$here/b2_${scheme}_${protocol}.prm" --set "Peridynamics/Horizon factor=$m"
      echo "$case,$scheme,$protocol,$m,$status,$seconds" >> "$csv"
    done
  done
done
