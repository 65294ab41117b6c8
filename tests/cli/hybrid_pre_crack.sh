#!/bin/sh
# hybrid_pre_crack.sh PDFE WORK B2: a pre-crack inside the PD cells of a
# hybrid (B2 coarse, the fixed band |y| <= 15 mm, and the adaptive hybrid
# from an all-FE start, its switching cells refined 0 and 1 times): the
# bonds it cuts lie between PD particles, so the damage map has damage only
# in PD cells (doc/theory.md §17.6, §17.9): a particle of an FE cell with
# damage > 0 would have a cut bond the FE cell does not have. One load step.
set -u
pdfe=$1 work=$2 b2=$3
status=0
run() {
  name=$1
  shift
  out=$work/out_hybrid_pre_crack_$name
  rm -rf "$out"
  "$pdfe" "$b2" --set Coupling/Method=splice --set Solver/Method=adr --set Output/Plots=false \
    --set "Output/Damage maps=" --stop-after 1 --output "$out" "$@" > "$out.log" 2>&1
  s=$?
  [ $s -eq 3 ] || { echo "$name: exit status $s, expected 3 (--stop-after):"; tail -3 "$out.log"; status=1; return; }
  awk -F, -v name="$name" 'NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
    { d = $col["damage"]; if ($col["pd"] == 0) { ++fe; if (d > 0) ++fe_damaged } else { ++pd; if (d > 0) ++pd_damaged } }
    END { print name ": " pd_damaged + 0 " of " pd + 0 " PD particles damaged, " fe_damaged + 0 " of " fe + 0 " in FE cells";
          exit !(pd_damaged > 0 && fe > 0 && fe_damaged == 0) }' "$out/damage_map_final.csv" || status=1
}
crack="Fracture/Pre-cracks=-0.025, 0.02; -0.02, 0.02"
run fixed --set "Coupling/PD region=box -0.03, 0.01, 0.03, 0.03" --set "$crack"
run adaptive --set "Coupling/PD region=none" --set Coupling/Adaptive=true --set "$crack"
run adaptive_refined --set "Coupling/PD region=none" --set Coupling/Adaptive=true --set "Coupling/Refinement levels=1" \
  --set "$crack"
exit $status
