#!/usr/bin/env bash
# B5 (Griffith: centre-cracked plate, 100 x 100 and 200 x 200 cells, m = 3)
# all-PD against the adaptive hybrid from an all-FE start (Coupling/Adaptive,
# doc/theory.md §17.9), ADR with the elastic shortcut, one run after the
# other. The LEFM onset is load factor 1. Builds pdfe (Release) if needed
# (BUILD=folder, default build/); writes results/<run>/, results/table.md and
# the plots. About 5 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*/summary.json' '*/load_steps.csv' '*/damage_map_final.png' '*.png'
source "$(dirname "$0")/../adaptive.sh"
for n in 100 200; do
  pair "b5_$n" "$root/benchmarks/b5_griffith/b5_$n.prm" --set "Loading/Elastic shortcut=true"
done
cat "$results/table.md"
/usr/bin/python3 "$here/../adaptive_plot.py" "$results" || echo "(no plot: $?)"
