#!/usr/bin/env bash
# P1's second half (doc/theory.md §18.7): the linear solves that Trilinos
# shares out, at 1 rank and 2 ranks, one thread each (Epetra and ML run on
# one thread), REPEAT times (default 3; the table takes medians), on B1 at
# mesh level LEVEL (default 6: 224,092 cells, m = 3):
#   fe        the FE reference alone (Q2 on the mesh refined once; no PD):
#             prepare = DoFs, constraints, sparsity and assembly; solve = ML set-up and CG
#   implicit  the implicit PD solve alone (no FE reference): prepare =
#             assembly (every rank: the whole K), Epetra copy and ML set-up; solve = CG
# Writes results/p1_linear_PHASES.csv (p1_linear_fe_implicit.csv by default).
#   benchmarks/parallel/linear.sh
#   LEVEL=4 REPEAT=1 PHASES=fe benchmarks/parallel/linear.sh     (a quick look)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD:-$here/../../build}
pdfe=$build/pdfe
level=${LEVEL:-6} repeat=${REPEAT:-3} phases=${PHASES:-fe implicit}
scene=$here/../b1_plate_hole_elastic/b1_locally_refined.prm
[ -x "$pdfe" ] || { echo "linear.sh: no $pdfe (build first: make build)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMPI_MCA_hwloc_base_binding_policy=none DEAL_II_NUM_THREADS=1
mkdir -p "$here/results"
csv=$here/results/p1_linear_$(echo $phases | tr " " _).csv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "phase,ranks,unknowns,iterations,prepare_s,solve_s,phase_s,wall_s,peak_mib_per_rank,result" > "$csv"
value() { sed -n "s/^  \"$1\": \(.*\),\?$/\1/p" "$2" | tr -d ','; }
for k in $(seq "$repeat"); do
  for phase in $phases; do
    for ranks in 1 2; do
      echo "run $k: $phase on $ranks rank(s)"
      case $phase in
        fe) args=(--set "Peridynamics/Enabled=false") ;;
        implicit) args=(--set "FE reference/Enabled=false" --set Solver/Method=implicit) ;;
      esac
      mpiexec -n $ranks "$pdfe" "$scene" --set "Mesh/Global refinements=$level" "${args[@]}" \
        --set Output/Plots=false --threads 1 --output "$work/run" > "$work/log"
      s=$work/run/summary.json
      peak=$(sed -n 's/^  "peak_memory_mib": \[\(.*\)\],\?$/\1/p' "$s" | tr -d ' ' | tr ',' '/')
      case $phase in
        fe) prepare=$(awk "BEGIN { print $(value fe_setup_seconds "$s") + $(value fe_assembly_seconds "$s") }")
            row="$(value fe_dofs "$s"),$(value fe_iterations "$s"),$prepare,$(value fe_solve_seconds "$s"),$(value fe_seconds "$s")"
            result=$(value stress_concentration_fe "$s") ;;
        implicit) prepare=$(value solver_setup_seconds "$s") solve=$(value solver_solve_seconds "$s")
            row="$((2 * $(value n_particles "$s"))),$(value linear_iterations "$s"),$prepare,$solve,$(awk "BEGIN { print $prepare + $solve }")"
            result=$(value stress_concentration_pd "$s") ;;
      esac
      echo "$phase,$ranks,$row,$(value wall_seconds "$s"),$peak,$result" >> "$csv"
    done
  done
done
python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = {}
for r in rows:
    by.setdefault((r["phase"], int(r["ranks"])), []).append(r)
def median(key, config):
    return statistics.median(float(r[key]) for r in by[config])
print("| phase | ranks | unknowns | CG iterations | prepare s | solve s | phase s (median of %d) | speed vs 1 rank | wall s | peak MiB per rank | Kt |" % len(by[(rows[0]["phase"], 1)]))
print("|---|---|---|---|---|---|---|---|---|---|---|")
for config in sorted(by):
    base = median("phase_s", (config[0], 1))
    print("| %s | %d | %s | %s | %.2f | %.2f | %.2f | %.2f | %.1f | %s | %s |" % (config[0], config[1], by[config][0]["unknowns"],
          "/".join(sorted(set(r["iterations"] for r in by[config]))), median("prepare_s", config), median("solve_s", config),
          median("phase_s", config), base / median("phase_s", config), median("wall_s", config), by[config][0]["peak_mib_per_rank"],
          "/".join(sorted(set(r["result"][:10] for r in by[config])))))
PY
