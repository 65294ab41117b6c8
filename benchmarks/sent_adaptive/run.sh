#!/usr/bin/env bash
# SENT (benchmarks/sent/: 100 x 200 cells, a = 0.3 W, load factor 1 = the LEFM
# onset) all-PD against the adaptive hybrid from an all-FE start
# (Coupling/Adaptive, doc/theory.md §17.9), ADR with the elastic shortcut,
# one run after the other. Builds pdfe (Release) if needed (BUILD=folder,
# default build/); writes results/<run>/, results/table.md and the plots.
# About 2 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*/summary.json' '*/load_steps.csv' '*/damage_map_final.png' '*.png'
source "$(dirname "$0")/../adaptive.sh"
pair sent "$root/benchmarks/sent/sent.prm" --set "Loading/Elastic shortcut=true"
# Coupling/Refinement levels (doc/theory.md §17.10): from 25 x 50 cells, the
# switching cells refined twice to the 100 x 200 cells of the others (the
# same horizon); then all-PD and this to all-PD's last equilibrium (step 33)
refined=(--set "Loading/Elastic shortcut=true" --set "Mesh/Rectangle/Subdivisions=25, 50" --set "Coupling/Refinement levels=2")
adaptive sent_refined_L2 sent_pd "$root/benchmarks/sent/sent.prm" "${refined[@]}"
variant sent_pd_to_step33 sent_pd "$root/benchmarks/sent/sent.prm" --set "Loading/Elastic shortcut=true" --stop-after 33
adaptive sent_refined_L2_to_step33 sent_pd_to_step33 "$root/benchmarks/sent/sent.prm" "${refined[@]}" --stop-after 33
cat "$results/table.md"
/usr/bin/python3 "$here/../adaptive_plot.py" "$results" || echo "(no plot: $?)"
