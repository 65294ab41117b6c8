#!/usr/bin/env bash
# B3 (pre-cracked plate with a hole, models A, B, C: 16,840 / 18,248 / 19,816
# cells) all-PD against the adaptive hybrid from an all-FE start
# (Coupling/Adaptive, doc/theory.md §17.9; the cells near the pre-crack
# switch at the first solve), ADR with the elastic shortcut, one run after the
# other. Builds pdfe (Release) if needed (BUILD=folder, default build/);
# writes results/<run>/, results/table.md and the plots. Model A only unless
# MODELS="a b c"; about 6 minutes per model on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*/summary.json' '*/load_steps.csv' '*/damage_map_final.png' '*.png'
source "$(dirname "$0")/../adaptive.sh"
for model in ${MODELS:-a}; do
  pair "b3_model_$model" "$root/benchmarks/b3_precracked_hole/b3_model_$model.prm" --set "Loading/Elastic shortcut=true"
done
# Coupling/Refinement levels (doc/theory.md §17.10): model A from the coarse
# mesh of the ctest (coarse_a.msh, 2,780 cells, 1.5 mm in the crack region),
# switching cells refined once (0.75 mm), with model A's horizon
adaptive b3_model_a_refined_L1 b3_model_a_pd "$root/benchmarks/b3_precracked_hole/b3_model_a.prm" \
  --set "Loading/Elastic shortcut=true" --set "Mesh/File=meshes/coarse_a.msh" --set "Coupling/Refinement levels=1" \
  --set "Peridynamics/Horizon=$(value b3_model_a_pd horizon)"
cat "$results/table.md"
/usr/bin/python3 "$here/../adaptive_plot.py" "$results" || echo "(no plot: $?)"
