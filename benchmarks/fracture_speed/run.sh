#!/usr/bin/env bash
# The elastic shortcut (doc/theory.md §12): fracture runs with
# `Loading/Elastic shortcut` true and false, one after the other on the same
# machine. Builds pdfe (Release) if needed (BUILD=folder, default build/),
# writes results/<case>_<on|off>/ and results/table.md. About 6 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*/summary.json' '*/load_steps.csv'
run() {
  local name=$1
  shift
  for s in true false; do
    local out=${name}_$([ $s = true ] && echo on || echo off)
    echo "== $out"
    "$pdfe" "$@" --set Output/Plots=false --set "Loading/Elastic shortcut=$s" --output "$results/$out" \
      > "$results/$out.log" 2>&1 || true
    tail -1 "$results/$out.log"
  done
}
b=$root/benchmarks
run default_adr
run default_implicit --set Solver/Method=implicit
run default_direct --set Solver/Method=implicit --set "Solver/Linear solver=direct"
run b3_coarse "$b/b3_precracked_hole/b3_coarse.prm"
run b5_coarse "$b/b5_griffith/b5_coarse.prm"
{
  echo "| case | shortcut | scaled steps | status | last equilibrium | bonds | fracture work [J] | iterations | linear iterations | wall [s] | off / on |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for c in default_adr default_implicit default_direct b3_coarse b5_coarse; do
    off=$(value ${c}_off wall_seconds)
    for s in on off; do
      echo "| $c | $s | $(value ${c}_$s elastic_shortcut_steps) | $(value ${c}_$s status) | $(value ${c}_$s largest_equilibrium_load_factor) | $(value ${c}_$s broken_bonds) | $(value ${c}_$s fracture_work) | $(value ${c}_$s iterations) | $(value ${c}_$s linear_iterations) | $(value ${c}_$s wall_seconds) | $(awk -v a="$off" -v b="$(value ${c}_$s wall_seconds)" 'BEGIN { printf "%.2f", a / b }') |"
    done
  done
} > "$results/table.md"
cat "$results/table.md"
