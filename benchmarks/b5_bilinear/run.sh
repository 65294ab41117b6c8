#!/usr/bin/env bash
# B5 (the Griffith plate, ../b5_griffith/) with three bond laws, ADR:
#   brittle   : the paper's brittle bond at the continuum s0 (Critical stretch = exact)
#   discrete  : brittle at the discrete calibration s* (doc/theory.md §3.3)
#   bilinear  : the calibrated bilinear bond, alpha = 0.5 (§3.2, §3.3)
# on 100 x 100 and 200 x 200 cells, m = 3, 4, 5, load steps of 0.025 sigma_c
# to 2 sigma_c (80 steps). MESHES="100" or MS="3" run a subset.
#   benchmarks/b5_bilinear/run.sh            (after `make build`; PDFE=... for another binary)
# Writes results/<case>/, results/<case>.log, results/runs.csv and
# results/table.md (table.py).
set -u
source "$(dirname "$0")/../run_case.sh"
csv=$out/runs.csv
echo "case,cells,m,law,status,seconds" > "$csv"
for cells in ${MESHES:-100 200}; do
  for m in ${MS:-3 4 5}; do
    for law in brittle discrete bilinear; do
      case $law in
        brittle)  args=(--set "Fracture/Critical stretch=exact") ;;
        discrete) args=(--set "Fracture/Critical stretch=discrete") ;;
        bilinear) args=(--set "Fracture/Critical stretch=discrete" --set "Fracture/Bond law=bilinear") ;;
      esac
      case=n${cells}_m${m}_$law
      echo "B5 $case"
      run_case "$case" "$here/../b5_griffith/b5_$cells.prm" --set "Peridynamics/Horizon factor=$m" \
        --set "Loading/Load steps=80" --set "Output/Frames=final" --set "Output/Damage maps=1" "${args[@]}"
      echo "$case,$cells,$m,$law,$status,$seconds" >> "$csv"
    done
  done
done
/usr/bin/python3 "$here/table.py" "$out"
