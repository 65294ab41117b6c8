#!/bin/sh
# hybrid_b1_coarse.sh PDFE WORK: the B1 mesh with 868 cells (Global
# refinements = 2), PD in r <= 15 mm, implicit direct, against the FE
# reference on the same mesh (Q2, Refinements = 0), free under traction
# (the gauge), clamped at y = min, and distorted (Random distortion 0.15).
# The Q2 hybrid must have at most half the all-PD error and at most 1.5
# times the Q1 hybrid's (at most the Q1 error on the distorted mesh), and
# the free body's momentum imbalance at most 2e-3 (5e-2 distorted). The
# clamped plate has no pins, and its imbalance is the splice's own (the
# reactions and the load, doc/theory.md §17.6: 0.0050 Q1, 0.0064 Q2): only
# reported.
# Before the fix of issue 31 item 8 (the layer's degrees of freedom between
# the FE cells and the first real particles were fitted, doc/theory.md
# §17.2) the Q2 error was 9.9 % (Q1 1.27 %, all-PD 3.67 %) with a momentum
# imbalance of 3.1e-3, 8.4 % clamped, 8.9 % distorted (imbalance 0.19).
set -u
pdfe=$1 work=$2
b1=$(dirname "$0")/../../benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm
value() { grep -o "\"$2\": [-0-9.e+]*" "$1/summary.json" | awk '{ print $2 }'; }
status=0
run() {
  out=$work/out_hybrid_b1_coarse_$1
  shift
  rm -rf "$out"
  "$pdfe" "$b1" --set "Mesh/Global refinements=2" --set "FE reference/Refinements=0" --set Solver/Method=implicit \
    --set "Solver/Linear solver=direct" --set Output/Plots=false --output "$out" "$@" > "$out.log" 2>&1 ||
    { echo "run $out failed:"; tail -3 "$out.log"; exit 1; }
}
for case in "free" "clamped" "distorted"; do
  case $case in
    free) extra="" ;;
    clamped) extra="Loads/Traction=y=max: normal 30e6|Loads/Prescribed displacement=y=min: 0, 0" ;;
    distorted) extra="Mesh/Random distortion=0.15" ;;
  esac
  # the case's own entries as --set arguments
  set --
  old_ifs=$IFS IFS='|'
  for entry in $extra; do set -- "$@" --set "$entry"; done
  IFS=$old_ifs
  run "${case}_pd" "$@"
  run "${case}_q1" "$@" --set Coupling/Method=splice --set "Coupling/PD region=disc 0, 0, 0.015" --set "Coupling/FE degree=1"
  run "${case}_q2" "$@" --set Coupling/Method=splice --set "Coupling/PD region=disc 0, 0, 0.015" --set "Coupling/FE degree=2"
  e_pd=$(value "$work/out_hybrid_b1_coarse_${case}_pd" error_u_rel_l2)
  e_q1=$(value "$work/out_hybrid_b1_coarse_${case}_q1" error_u_rel_l2)
  e_q2=$(value "$work/out_hybrid_b1_coarse_${case}_q2" error_u_rel_l2)
  m_q1=$(value "$work/out_hybrid_b1_coarse_${case}_q1" momentum_imbalance)
  m_q2=$(value "$work/out_hybrid_b1_coarse_${case}_q2" momentum_imbalance)
  echo "$case: error_u_rel_l2 all-PD $e_pd, Q1 $e_q1, Q2 $e_q2; momentum imbalance Q1 $m_q1, Q2 $m_q2"
  awk -v c="$case" "BEGIN { ratio = c == \"distorted\" ? 1 : 1.5; most = c == \"distorted\" ? 5e-2 : c == \"clamped\" ? 1 : 2e-3;
    exit !($e_q2 <= 0.5 * $e_pd && $e_q2 <= ratio * $e_q1 && $m_q2 <= most) }" || { echo "  FAILED"; status=1; }
done
exit $status
