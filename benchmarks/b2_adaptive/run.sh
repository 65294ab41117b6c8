#!/usr/bin/env bash
# B2 (the default scene: plate with a hole, brittle, the paper's locally
# refined mesh, 14,032 cells, m = 3, 20 load steps) all-PD against the
# adaptive hybrid from an all-FE start (Coupling/Adaptive, doc/theory.md
# §17.9): ADR with the elastic shortcut off and on; then the sensitivity to
# alpha (Switch strain fraction) and the margin (Switch margin), and all-PD
# with the ADR tolerance varied (the crack's run is sensitive to it). One run
# after the other on the same machine. Builds pdfe (Release) if needed
# (BUILD=folder, default build/); writes results/<run>/, results/table.md and
# results/time_vs_pd_cells.png. About 10 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*/summary.json' '*/load_steps.csv' '*/damage_map_final.png' '*.png'
source "$(dirname "$0")/../adaptive.sh"
pair b2 "" --set Output/Plots=true
pair b2_shortcut "" --set Output/Plots=false --set "Loading/Elastic shortcut=true"
# the step where the crack runs is sensitive to round-off: all-PD with the
# ADR tolerance a little tighter and looser (the hybrid solves its load
# steps by a linear solve, so its tolerance does not change them)
for tolerance in 5e-7 2e-6; do
  variant "b2_pd_tolerance$tolerance" b2_pd "" --set Output/Plots=false --set "Solver/Tolerance=$tolerance"
done
for alpha in 0.3 0.5 0.7; do
  for margin in 0.5 1 2; do
    [ $alpha = 0.5 ] && [ $margin = 1 ] && continue
    adaptive "b2_alpha${alpha}_margin${margin}" b2_pd "" --set Output/Plots=false \
      --set "Coupling/Switch strain fraction=$alpha" --set "Coupling/Switch margin=$margin"
  done
done
# Coupling/Refinement levels (doc/theory.md §17.10): from the level-3 mesh
# without the band (2,560 cells), the switching cells refined twice to the
# paper's band cells, with the paper's horizon (all-PD's)
adaptive b2_refined_L2 b2_pd "" --set Output/Plots=false --set "Mesh/Global refinements=3" \
  --set "Mesh/Local refinement/Levels=0" --set "Coupling/Refinement levels=2" \
  --set "Peridynamics/Horizon=$(value b2_pd horizon)"
cat "$results/table.md"
/usr/bin/python3 "$here/../adaptive_plot.py" "$results" || echo "(no plot: $?)"
