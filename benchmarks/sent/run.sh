#!/usr/bin/env bash
# SENT (sent.prm): ADR and the implicit SLA (CG + AMG and CHOLMOD), each with and without the
# elastic shortcut (doc/theory.md §12), one after the other on this machine.
# Builds pdfe (Release) if needed (BUILD=folder, default build/), writes
# results/<case>/ and results/table.md. About 3 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*/summary.json' '*/load_steps.csv'
cases=()
for method in adr implicit direct; do
  for s in true false; do
    c=${method}_$([ $s = true ] && echo on || echo off)
    cases+=("$c")
    echo "== $c"
    solver=(--set Solver/Method=$method)
    [ $method = direct ] && solver=(--set Solver/Method=implicit --set "Solver/Linear solver=direct")
    "$pdfe" "$here/sent.prm" --set Output/Plots=false "${solver[@]}" \
      --set "Loading/Elastic shortcut=$s" --output "$results/$c" > "$results/$c.log" 2>&1 || true
    tail -1 "$results/$c.log"
  done
done
{
  echo "| case | scaled steps | status | last equilibrium [σ_c] | failed at [σ_c] | bonds | fracture work [J] | iterations | linear iterations | wall [s] |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for c in "${cases[@]}"; do
    echo "| $c | $(value $c elastic_shortcut_steps) | $(value $c status) | $(value $c largest_equilibrium_load_factor) | $(value $c final_load_factor) | $(value $c broken_bonds) | $(value $c fracture_work) | $(value $c iterations) | $(value $c linear_iterations) | $(value $c wall_seconds) |"
  done
} > "$results/table.md"
cat "$results/table.md"
