#!/usr/bin/env bash
# Regenerates results/ for B1: the four mesh schemes x horizon factor m = 2..5 x
# stiffness correction none | energy | tensor, plus the FE convergence check.
#   benchmarks/b1_plate_hole_elastic/sweep.sh        (after `make build`)
# Writes results/results.csv, results/results.md, results/error_vs_m.png and
# results/runs/<scheme>_m<m>_<correction>/ (fields, profiles, summary.json).
set -u
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${PDFE:-$here/../../build/pdfe}
out=$here/results
mkdir -p "$out/runs"

# value of "key" in a summary.json (one key per line)
value() { sed -n "s/^  \"$2\": \(.*\)$/\1/p" "$1" | sed 's/,$//; s/"//g'; }

csv=$out/results.csv
echo "scheme,m,correction,status,n_particles,n_bonds,iterations,converged,error_u_rel_l2,scf_fe,scf_pd,adr_seconds,fe_seconds,wall_seconds,bond_evaluations_per_second" > "$csv"
for scheme in locally_refined oriented irregular_sparse irregular_dense; do
  for m in 2 3 4 5; do
    for correction in none energy tensor; do
      run=$out/runs/${scheme}_m${m}_${correction}
      echo "B1 $scheme m=$m correction=$correction"
      "$pdfe" "$here/b1_$scheme.prm" --set "Peridynamics/Horizon factor=$m" \
        --set "Peridynamics/Stiffness correction=$correction" --output "$run" > "$run.log" 2>&1
      status=$?
      s=$run/summary.json
      if [ -f "$s" ]; then
        row="$(value $s n_particles),$(value $s n_bonds),$(value $s iterations),$(value $s converged),$(value $s error_u_rel_l2),$(value $s stress_concentration_fe),$(value $s stress_concentration_pd),$(value $s adr_seconds),$(value $s fe_seconds),$(value $s wall_seconds),$(value $s bond_evaluations_per_second)"
      else
        row=",,,,,,,,,,"
        tail -n 1 "$run.log"
      fi
      echo "$scheme,$m,$correction,$status,$row" >> "$csv"
    done
  done
done

# FE convergence: the hole-edge stress for one and two refinements (locally refined mesh)
fe_csv=$out/fe_convergence.csv
echo "refinements,fe_dofs,scf_fe,fe_seconds" > "$fe_csv"
for r in 0 1 2; do
  run=$out/runs/fe_only_refinements$r
  "$pdfe" "$here/b1_locally_refined.prm" --set "Peridynamics/Enabled=false" \
    --set "FE reference/Refinements=$r" --output "$run" > "$run.log" 2>&1
  s=$run/summary.json
  echo "$r,$(value $s fe_dofs),$(value $s stress_concentration_fe),$(value $s fe_seconds)" >> "$fe_csv"
done

"$here/report.sh"
