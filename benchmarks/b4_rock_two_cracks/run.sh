#!/usr/bin/env bash
# Runs B4: the nine models (A, B, C, A1-A6) x two loading rates.
#   benchmarks/b4_rock_two_cracks/run.sh               (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/b4_rock_two_cracks/run.sh [fast|slow]
#   MODELS="a c" benchmarks/b4_rock_two_cracks/run.sh slow      (some models only)
# fast: 1e-6 mm per ADR iteration (the scenes' Ramp rate 5e-5 with D = 2e-5 m);
# slow: 1e-7 mm per iteration (Ramp rate 5e-6, 10x the iterations).
# Each case writes results/model_<x>_<rate>/ (fields, damage maps, stress-strain
# curve, summary.json) and results/model_<x>_<rate>.log; results/runs.csv lists
# the exit status and wall time. The scenes come from make_scenes.py.
set -u
source "$(dirname "$0")/../run_case.sh"
rates=${1:-fast slow}

csv=$out/runs.csv
[ -f "$csv" ] || echo "case,model,rate,status,seconds" > "$csv"
for rate in $rates; do
  case $rate in
    fast) set_rate=() ;;
    slow) set_rate=(--set "Loading/Ramp rate=5e-06" --set "Solver/Maximum iterations=1000000") ;;
    *) echo "unknown rate '$rate' (fast or slow)"; exit 2 ;;
  esac
  for model in ${MODELS:-a b c a1 a2 a3 a4 a5 a6}; do
    case=model_${model}_$rate
    echo "B4 $case"
    run_case "$case" "$here/b4_model_$model.prm" "${set_rate[@]}"
    echo "$case,$model,$rate,$status,$seconds" >> "$csv"
  done
done
