#!/usr/bin/env bash
# B5 (the Griffith plate, ../b5_griffith/) with three bond laws and both solvers:
#   brittle   : the paper's brittle bond at the continuum s0 (Critical stretch = exact)
#   discrete  : brittle at the discrete calibration s* (doc/theory.md §3.3)
#   bilinear  : the calibrated bilinear bond, alpha = 0.5 (§3.2, §3.3)
# solvers: ADR (tolerance 1e-7, the elastic shortcut: at 1e-6 ADR reads the
# onset of softening bonds high, see the README) and the implicit SLA (CHOLMOD;
# bilinear bonds as a saw-tooth of 32 and of 64 teeth, §3.4),
# on 100 x 100 and 200 x 200 cells, m = 3, 4, 5, load steps of 0.025 sigma_c
# to 2 sigma_c (80 steps). MESHES="100", MS="3", SOLVERS="sla" run a subset;
# each run replaces its row of results/runs.csv.
#   benchmarks/b5_bilinear/run.sh            (after `make build`; PDFE=... for another binary)
# Writes results/<case>/, results/<case>.log, results/runs.csv and
# results/table.md (table.py).
set -u
source "$(dirname "$0")/../run_case.sh"
csv=$out/runs.csv
[ -f "$csv" ] || echo "case,cells,m,law,solver,status,seconds" > "$csv"
for cells in ${MESHES:-100 200}; do
  for m in ${MS:-3 4 5}; do
    for solver in ${SOLVERS:-adr sla}; do
      laws="brittle discrete bilinear"
      [ "$solver" = sla ] && laws="brittle discrete bilinear bilinear64"
      for law in $laws; do
        case $law in
          brittle)    args=(--set "Fracture/Critical stretch=exact") ;;
          discrete)   args=(--set "Fracture/Critical stretch=discrete") ;;
          bilinear)   args=(--set "Fracture/Critical stretch=discrete" --set "Fracture/Bond law=bilinear") ;;
          bilinear64) args=(--set "Fracture/Critical stretch=discrete" --set "Fracture/Bond law=bilinear" --set "Fracture/Teeth=64") ;;
        esac
        case $solver in
          adr) args+=(--set "Solver/Tolerance=1e-7") ;;
          sla) args+=(--set Solver/Method=implicit --set "Solver/Linear solver=direct") ;;
        esac
        case=n${cells}_m${m}_${law}_$solver
        echo "B5 $case"
        run_case "$case" "$here/../b5_griffith/b5_$cells.prm" --set "Peridynamics/Horizon factor=$m" \
          --set "Loading/Load steps=80" --set "Loading/Elastic shortcut=true" --set "Output/Frames=final" \
          --set "Output/Damage maps=1" "${args[@]}"
        sed -i "/^$case,/d" "$csv"
        echo "$case,$cells,$m,$law,$solver,$status,$seconds" >> "$csv"
      done
    done
  done
done
/usr/bin/python3 "$here/table.py" "$out"
