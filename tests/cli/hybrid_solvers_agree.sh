#!/bin/sh
# hybrid_solvers_agree.sh PDFE WORK: B1-H (the B1 mesh with 3,496 cells, PD in
# r <= 10 mm, Q1) solved by UMFPACK, by GMRES + AMG and by ADR (tolerance
# 1e-10): the displacements along the top and left edges (profile_*.csv)
# agree to 1e-6 relative (L2), and each run reports its solver.
set -u
pdfe=$1 work=$2
b1=$(dirname "$0")/../../benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm
run() {
  out=$work/out_hybrid_agree_$1
  shift
  rm -rf "$out"
  "$pdfe" "$b1" --set "Mesh/Global refinements=3" --set Coupling/Method=splice --set "Coupling/PD region=disc 0, 0, 0.010" \
    --set Output/Plots=false --set "FE reference/Enabled=false" --output "$out" "$@" > "$out.log" 2>&1 ||
    { echo "run $out failed:"; tail -3 "$out.log"; exit 1; }
  grep -o '"\(solver\|iterations\|linear_iterations\|residual\)": [^,]*' "$out/summary.json" | tr '\n' ' '
  echo "($(grep -o '"wall_seconds": [0-9.]*' "$out/summary.json"))"
}
run direct --set Solver/Method=implicit --set "Solver/Linear solver=direct"
run gmres --set Solver/Method=implicit --set "Solver/Linear solver=gmres-amg"
run adr --set Solver/Method=adr --set Solver/Tolerance=1e-10
status=0
for other in gmres adr; do
  for edge in y_max x_min; do
    paste -d, "$work/out_hybrid_agree_direct/profile_$edge.csv" "$work/out_hybrid_agree_$other/profile_$edge.csv" |
      awk -F, -v name="$other, $edge" 'NR == 1 { n = NF / 2; for (c = 1; c <= n; ++c) col[$c] = c; next }
        { for (k = 0; k < 2; ++k) { c = k ? col["pd_u_y"] : col["pd_u_x"]; d = $c - $(c + n); diff += d * d; size += $c * $c } }
        END { r = sqrt(diff / size); print name ": relative L2 difference " r; exit !(size > 0 && r <= 1e-6) }' || status=1
  done
done
exit $status
