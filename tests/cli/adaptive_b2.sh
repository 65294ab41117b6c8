#!/bin/sh
# adaptive_b2.sh PDFE WORK: B2 coarse (b2_coarse.prm: 868 cells, m = 3, 20
# load steps, ADR) as the adaptive hybrid (Coupling/Adaptive, doc/theory.md
# §17.9) from an all-FE start, against all-PD on the same mesh. Passes when
# - the PD region grows where the FE strain reaches alpha s0 (the first
#   switch before any bond breaks) and never shrinks (pd_cells in
#   load_steps.csv never decreases), the log reports every switch, and every
#   frame carries the `model` field;
# - the run ends as a failed specimen, not by a bond broken within 2 delta of
#   an FE cell (which ends it with a numerical failure naming the cell);
# - the cracks run along y = 0 to both side edges (|x| > 20 mm of 25 mm), the
#   cells with damage >= 1/2 all within |y| <= 2 mm;
# - its last equilibrium load equals all-PD's or is one step (0.05) off.
set -u
pdfe=$1 work=$2
b2=$(dirname "$0")/../../benchmarks/b2_plate_hole_brittle/b2_coarse.prm
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
run() {
  name=$1 out=$work/out_adaptive_b2_$1
  shift
  rm -rf "$out"
  "$pdfe" "$b2" --set Solver/Method=adr --set Output/Plots=false --output "$out" "$@" > "$out.log" 2>&1
  status=$(value "$out" status)
  echo "$name: $status, last equilibrium $(value "$out" largest_equilibrium_load_factor), crack x $(value "$out" crack_x_min) .. $(value "$out" crack_x_max), $(value "$out" broken_bonds) bonds, $(value "$out" wall_seconds) s"
  [ "$status" = specimen_failed ] || { echo "  expected specimen_failed:"; tail -2 "$out.log"; exit 1; }
}
run all_pd
run adaptive --set Coupling/Method=splice --set "Coupling/PD region=none" --set Coupling/Adaptive=true
pd=$work/out_adaptive_b2_all_pd a=$work/out_adaptive_b2_adaptive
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
