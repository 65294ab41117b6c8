#!/usr/bin/env bash
# B1-H and B2-H (doc/theory.md §17): the PD/FE splice hybrid against PD
# everywhere on the same mesh. Builds pdfe (Release) if needed, runs every
# case into results/<case>/ and writes results/table.md (BUILD=folder picks
# the build folder, default build/). About 4 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/../prepare.sh" '*.time' '*/summary.json'
b1=$root/benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm
b2=$root/benchmarks/b2_plate_hole_brittle/b2_locally_refined_steps.prm
run() {
  local name=$1 scene=$2
  shift 2
  echo "== $name"
  /usr/bin/time -f "%e %M" -o "$results/$name.time" "$pdfe" "$scene" --set Output/Plots=false \
    --output "$results/$name" "$@" > "$results/$name.log" 2>&1 || true
  tail -1 "$results/$name.log"
}
hybrid=(--set Coupling/Method=splice)
direct=(--set Solver/Method=implicit --set "Solver/Linear solver=direct")
run b1_all_pd "$b1" "${direct[@]}"
for r in 0.0075 0.010; do
  for q in 1 2; do
    run "b1_r${r}_q$q" "$b1" "${direct[@]}" "${hybrid[@]}" --set "Coupling/PD region=disc 0, 0, $r" --set "Coupling/FE degree=$q"
  done
  run "b1_r${r}_q1_adr" "$b1" --set Solver/Method=adr "${hybrid[@]}" --set "Coupling/PD region=disc 0, 0, $r"
done
run b2_all_pd "$b2" --set Solver/Method=adr
for y in 0.007 0.010; do
  run "b2_band${y#0.0}" "$b2" --set Solver/Method=adr "${hybrid[@]}" --set "Coupling/PD region=box -0.03, -$y, 0.03, $y"
done
{
  echo "| case | PD cells | error_u_rel_l2 | SCF | momentum imbalance | iterations | wall [s] | peak [MB] |"
  echo "|---|---|---|---|---|---|---|---|"
  for c in b1_all_pd b1_r0.0075_q1 b1_r0.0075_q2 b1_r0.0075_q1_adr b1_r0.010_q1 b1_r0.010_q2 b1_r0.010_q1_adr; do
    read -r wall kb < <(tail -1 "$results/$c.time")
    echo "| $c | $(value $c pd_cells) | $(value $c error_u_rel_l2) | $(value $c stress_concentration_pd) | $(value $c momentum_imbalance) | $(value $c iterations) | $wall | $((kb / 1000)) |"
  done
  echo
  echo "| case | status | last equilibrium | crack x | deviation [m] | fracture work [J] | bonds | ADR iterations | wall [s] | peak [MB] |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for c in b2_all_pd b2_band07 b2_band10; do
    read -r wall kb < <(tail -1 "$results/$c.time")
    echo "| $c | $(value $c status) | $(value $c largest_equilibrium_load_factor) | $(value $c crack_x_min) .. $(value $c crack_x_max) | $(value $c crack_deviation) | $(value $c fracture_work) | $(value $c broken_bonds) | $(value $c iterations) | $wall | $((kb / 1000)) |"
  done
} > "$results/table.md"
cat "$results/table.md"
