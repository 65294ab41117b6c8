#!/bin/bash
# adaptive_b2.sh PDFE WORK [refined]: B2 coarse (b2_coarse.prm: 868 cells,
# m = 3, 20 load steps, ADR) as the adaptive hybrid (Coupling/Adaptive,
# doc/theory.md §17.9) from an all-FE start, against all-PD on the same mesh.
# With `refined` (Coupling/Refinement levels, §17.10): the hybrid starts from
# the mesh without its band (640 cells) and refines the cells it switches
# once, with b2_coarse's horizon; all-PD runs on that mesh refined once
# everywhere (2,560 cells, the same horizon): PD everywhere at the resolution
# the hybrid refines to. Passes when
# - the PD region grows where the FE strain reaches alpha s0 (the first
#   switch before any bond breaks) and never shrinks (pd_cells in
#   load_steps.csv never decreases), the log reports every switch, and every
#   frame carries the `model` field; refined: the particle count never
#   decreases and the log reports every refinement;
# - the run ends as a failed specimen, not by a bond broken within 2 delta of
#   an FE cell (which ends it with a numerical failure naming the cell);
# - the cracks run along y = 0 to both side edges (|x| > 20 mm of 25 mm), the
#   cells with damage >= 1/2 all within |y| <= 2 mm;
# - its last equilibrium load equals all-PD's or is one step (0.05) off.
set -u
pdfe=$1 work=$2 mode=${3:-}
b2=$(dirname "$0")/../../benchmarks/b2_plate_hole_brittle/b2_coarse.prm
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
pd_args=() adaptive_args=()
if [ "$mode" = refined ]; then
  # b2_coarse.prm's horizon (m = 3 on its largest cells)
  horizon=0.0036645188392719153
  pd_args=(--set "Mesh/Local refinement/Levels=0" --set "Mesh/Global refinements=3" --set "Peridynamics/Horizon=$horizon")
  adaptive_args=(--set "Mesh/Local refinement/Levels=0" --set "Coupling/Refinement levels=1" --set "Peridynamics/Horizon=$horizon")
fi
run() {
  name=$1 out=$work/out_adaptive_b2_$mode$1
  shift
  rm -rf "$out"
  "$pdfe" "$b2" --set Solver/Method=adr --set Output/Plots=false --output "$out" "$@" > "$out.log" 2>&1
  status=$(value "$out" status)
  echo "$name: $status, last equilibrium $(value "$out" largest_equilibrium_load_factor), crack x $(value "$out" crack_x_min) .. $(value "$out" crack_x_max), $(value "$out" broken_bonds) bonds, $(value "$out" wall_seconds) s"
  [ "$status" = specimen_failed ] || { echo "  expected specimen_failed:"; tail -2 "$out.log"; exit 1; }
}
run all_pd "${pd_args[@]}"
run adaptive --set Coupling/Method=splice --set "Coupling/PD region=none" --set Coupling/Adaptive=true "${adaptive_args[@]}"
pd=$work/out_adaptive_b2_${mode}all_pd a=$work/out_adaptive_b2_${mode}adaptive
echo "adaptive: $(value $a switch_events) switches, first at load factor $(value $a first_switch_load_factor), $(value $a pd_cells_final) PD cells at the end"
switches=$(grep -c "switch at load factor" "$a.log")
[ "$switches" -ge 1 ] && [ "$switches" -eq "$(value $a switch_events)" ] ||
  { echo "the log reports $switches switches, the summary $(value $a switch_events)"; exit 1; }
# pd_cells per state: starts at 0, never decreases; the first switch comes before the first broken bond
awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) { if ($c == "pd_cells") p = c; if ($c == "broken_bonds") b = c }; next }
  { if ($p < last) { print "pd_cells fell from " last " to " $p " at step " $1; bad = 1 }
    if ($p > 0 && first_pd == 0) first_pd = $1
    if ($b > 0 && first_broken == 0) first_broken = $1
    last = $p }
  END { if (!p || !b) { print "no pd_cells or broken_bonds column"; exit 1 }
        printf "PD cells from step %d on, the first broken bond in step %d\n", first_pd, first_broken
        exit bad || first_pd == 0 || first_pd > first_broken }' "$a/load_steps.csv" || exit 1
if [ "$mode" = refined ]; then
  # every switch that refines logs at least one refinement (the hybrid on the refined mesh may ask for more)
  refined=$(grep -c "^    refined: " "$a.log")
  [ "$(value $a refining_switches)" -ge 1 ] && [ "$refined" -ge "$(value $a refining_switches)" ] ||
    { echo "the log reports $refined refinements for $(value $a refining_switches) refining switches"; exit 1; }
  awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) if ($c == "particles") p = c; next }
    { if ($p < last) { print "particles fell from " last " to " $p " at step " $1; bad = 1 }; last = $p }
    END { if (!p) { print "no particles column"; exit 1 }; printf "%d refinements, %d particles at the end\n", '"$refined"', last; exit bad }' \
    "$a/load_steps.csv" || exit 1
fi
for f in "$a"/frames/*.vtu; do
  grep -q 'Name="model"' "$f" || { echo "$f has no model field"; exit 1; }
done
awk -F, 'NR > 1 && $3 >= 0.5 { n++; if ($2 > 0.002 || $2 < -0.002) off++ }
  END { printf "%d cells with damage >= 1/2, %d of them beyond |y| = 2 mm\n", n, off; exit n == 0 || off > 0 }' \
  "$a/damage_map_final.csv" || exit 1
awk -v l0="$(value $pd largest_equilibrium_load_factor)" -v l1="$(value $a largest_equilibrium_load_factor)" \
    -v x0="$(value $a crack_x_min)" -v x1="$(value $a crack_x_max)" 'BEGIN {
  dl = l1 - l0; if (dl < 0) dl = -dl
  printf "adaptive - all-PD: last equilibrium %+.3g\n", l1 - l0
  exit !(x0 < -0.02 && x1 > 0.02 && dl <= 0.05 + 1e-9)
}'
