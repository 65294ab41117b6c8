#!/bin/sh
# hybrid_b2.sh PDFE WORK: B2-H coarse (b2_coarse.prm: 868 cells, m = 3, 20
# load steps, ADR): the splice hybrid with a fixed PD band |y| <= 15 mm (FE
# outside; 2 delta = 7.3 mm) against all-PD on the same mesh. (With 12 mm,
# since the sums are exact (doc/theory.md §18.2), the failing step's
# unstable run branches to y = -8.1 mm, within 2 delta of an FE cell, and
# the run ends on that guard.) Passes when the hybrid's cracks run along
# y = 0 to both side edges (|x| > 20 mm of 25 mm), its last equilibrium load
# equals all-PD's or is one step (0.05) off, its crack deviation (26) is
# within 0.15 mm of all-PD's, its fracture work within 5 % of all-PD's, and
# it ends as a failed specimen, not by a broken bond within 2 delta of an FE
# cell (which ends the run with a numerical failure naming the cell).
# All-PD's fracture work is itself not reproducible to 5 %: the brittle
# crack's last bonds depend on round-off, and with the ADR tolerance 1e-6,
# 3e-7, 1e-7 it took 5.28, 5.12, 5.08 mJ on an AVX2 machine (where the
# hybrid took 4.96), 5.12 at 1e-6 on an AVX-512 one. So all-PD runs at those
# three tolerances, and "within 5 %" is of the range they span. So does the
# deviation of that crack (1.99, 2.03, 2.19 mm at 1e-6, 3e-7, 1e-7 since
# issue 31's force kernel, 2.03, 2.03, 1.99 before; the hybrid 2.16), so
# "within 0.15 mm" is of that range too.
set -u
pdfe=$1 work=$2
b2=$(dirname "$0")/../../benchmarks/b2_plate_hole_brittle/b2_coarse.prm
value() { grep -o "\"$2\": [^,}]*" "$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
run() {
  name=$1 out=$work/out_hybrid_b2_$1
  shift
  rm -rf "$out"
  "$pdfe" "$b2" --set Solver/Method=adr --set Output/Plots=false --output "$out" "$@" > "$out.log" 2>&1
  status=$(value "$out" status)
  echo "$name: $status, last equilibrium $(value "$out" largest_equilibrium_load_factor), crack x $(value "$out" crack_x_min) .. $(value "$out" crack_x_max), deviation $(value "$out" crack_deviation) m, fracture work $(value "$out" fracture_work) J, $(value "$out" broken_bonds) bonds, $(value "$out" wall_seconds) s"
  [ "$status" = specimen_failed ] || { echo "  expected specimen_failed:"; tail -2 "$out.log"; exit 1; }
}
run all_pd
run all_pd_3e-7 --set Solver/Tolerance=3e-7
run all_pd_1e-7 --set Solver/Tolerance=1e-7
run hybrid --set Coupling/Method=splice --set "Coupling/PD region=box -0.03, -0.015, 0.03, 0.015"
pd=$work/out_hybrid_b2_all_pd h=$work/out_hybrid_b2_hybrid
# the switching indicator (doc/theory.md §17.8) is evaluated and reported
[ -n "$(value $h fe_switch_indicator_max)" ] || { echo "no fe_switch_indicator_max in the hybrid's summary"; exit 1; }
echo "hybrid: largest FE principal strain $(value $h fe_switch_indicator_max) s0, $(value $h fe_cells_above_switch_strain) FE cells at 0.5 s0 or more"
awk -v l0="$(value $pd largest_equilibrium_load_factor)" -v l1="$(value $h largest_equilibrium_load_factor)" \
    -v d0="$(value $pd crack_deviation)" -v d1="$(value $h crack_deviation)" \
    -v da="$(value ${pd}_3e-7 crack_deviation)" -v db="$(value ${pd}_1e-7 crack_deviation)" \
    -v w0="$(value $pd fracture_work)" -v w1="$(value $h fracture_work)" \
    -v wa="$(value ${pd}_3e-7 fracture_work)" -v wb="$(value ${pd}_1e-7 fracture_work)" \
    -v x0="$(value $h crack_x_min)" -v x1="$(value $h crack_x_max)" 'BEGIN {
  dl = l1 - l0; if (dl < 0) dl = -dl
  dlo = d0; dhi = d0
  if (da < dlo) dlo = da; if (db < dlo) dlo = db; if (da > dhi) dhi = da; if (db > dhi) dhi = db
  dd = d1 < dlo ? dlo - d1 : d1 > dhi ? d1 - dhi : 0
  lo = w0; hi = w0
  if (wa < lo) lo = wa; if (wb < lo) lo = wb; if (wa > hi) hi = wa; if (wb > hi) hi = wb
  dw = w1 < lo ? (lo - w1) / lo : w1 > hi ? (w1 - hi) / hi : 0
  printf "hybrid - all-PD: last equilibrium %+.3g, deviation %.3g mm outside %.4g .. %.4g mm, fracture work %.4g J against all-PD %.4g .. %.4g J (%.2f %% outside)\n", l1 - l0, dd * 1e3, dlo * 1e3, dhi * 1e3, w1, lo, hi, 100 * dw
  exit !(x0 < -0.02 && x1 > 0.02 && dl <= 0.05 + 1e-9 && dd <= 0.15e-3 && dw <= 0.05)
}'
