#!/bin/sh
# hybrid_b1.sh PDFE WORK: B1-H on the B1 mesh with 2 global refinements less
# (3,496 cells): the splice hybrid with PD around the hole against all-PD on
# the same mesh, both against the FE reference. Each hybrid must have at most
# half the all-PD displacement error, a stress concentration within 0.10 of
# all-PD's (the hole edge is PD in both), a momentum imbalance <= 1e-3, and
# fields.vtu with the cell data 'model' (FE, ghost, layer, PD) and the stress
# (stress_xx, _yy, _xy: the FE field's in FE cells, the PD one's in PD cells).
set -u
pdfe=$1 work=$2
b1=$(dirname "$0")/../../benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm
value() { grep -o "\"$2\": [-0-9.e+]*" "$1/summary.json" | awk '{ print $2 }'; }
run() {
  out=$work/out_hybrid_b1_$1
  shift
  rm -rf "$out"
  "$pdfe" "$b1" --set "Mesh/Global refinements=3" --set Solver/Method=implicit --set "Solver/Linear solver=direct" \
    --set Output/Plots=false --output "$out" "$@" > "$out.log" 2>&1 || { echo "run $out failed:"; tail -3 "$out.log"; exit 1; }
}
run all_pd
e_pd=$(value "$work/out_hybrid_b1_all_pd" error_u_rel_l2)
scf_pd=$(value "$work/out_hybrid_b1_all_pd" stress_concentration_pd)
echo "all-PD: error_u_rel_l2 $e_pd, stress concentration $scf_pd"
status=0
for case in "q1_r10:disc 0, 0, 0.010:1" "q2_r10:disc 0, 0, 0.010:2" "q1_r7.5:disc 0, 0, 0.0075:1"; do
  name=${case%%:*} rest=${case#*:}
  region=${rest%:*} degree=${rest##*:}
  run "$name" --set Coupling/Method=splice --set "Coupling/PD region=$region" --set "Coupling/FE degree=$degree"
  out=$work/out_hybrid_b1_$name
  e=$(value "$out" error_u_rel_l2) scf=$(value "$out" stress_concentration_pd) m=$(value "$out" momentum_imbalance)
  echo "$name ($region, Q$degree): error_u_rel_l2 $e ($(awk "BEGIN { print $e / $e_pd }") x all-PD), stress concentration $scf, momentum imbalance $m, $(value "$out" pd_cells) PD cells"
  for data in model stress_xx stress_yy stress_xy; do
    grep -q "Name=\"$data\"" "$out/fields.vtu" || { echo "  no cell data '$data' in $out/fields.vtu"; status=1; }
  done
  awk "BEGIN { d = $scf - $scf_pd; if (d < 0) d = -d; exit !($e <= 0.5 * $e_pd && d <= 0.10 && $m <= 1e-3) }" || { echo "  FAILED"; status=1; }
done
exit $status
