#!/usr/bin/env bash
# P1 of doc/theory.md §18 with the pdfe program itself: B1 at mesh level
# LEVEL (default 6: 224,092 particles), m = 3, ADR to the scene's tolerance
# without the FE reference, as 1 rank x 2 threads and 2 ranks x 1 thread,
# REPEAT times each (default 3; the table takes medians). Every rank builds
# the whole model (doc/theory.md §18.6), so only the ADR phase is shared out;
# the table gives it apart from the wall time. Writes results/p1_program.csv.
#   benchmarks/parallel/program.sh
#   LEVEL=4 REPEAT=1 benchmarks/parallel/program.sh     (a quick look)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD:-$here/../../build}
pdfe=$build/pdfe
level=${LEVEL:-6} repeat=${REPEAT:-3}
scene=$here/../b1_plate_hole_elastic/b1_locally_refined.prm
[ -x "$pdfe" ] || { echo "program.sh: no $pdfe (build first: make build)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMPI_MCA_hwloc_base_binding_policy=none
mkdir -p "$here/results"
csv=$here/results/p1_program.csv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "ranks,threads,particles,iterations,adr_s,wall_s,peak_mib_per_rank,fields_md5" > "$csv"
value() { sed -n "s/^  \"$1\": \(.*\),\?$/\1/p" "$2" | tr -d ','; }
for k in $(seq "$repeat"); do
  for config in "1 2" "2 1"; do
    set -- $config
    echo "run $k: $1 rank(s) x $2 thread(s)"
    DEAL_II_NUM_THREADS=$2 mpiexec -n "$1" "$pdfe" "$scene" --set "Mesh/Global refinements=$level" \
      --set "FE reference/Enabled=false" --set Output/Plots=false --threads "$2" --output "$work/run" > "$work/log"
    s=$work/run/summary.json
    its=$(value iterations "$s") adr=$(value solver_solve_seconds "$s")
    peak=$(sed -n 's/^  "peak_memory_mib": \[\(.*\)\],\?$/\1/p' "$s" | tr -d ' ' | tr ',' '/')
    echo "$1,$2,$(value n_particles "$s"),$its,$adr,$(value wall_seconds "$s"),$peak,$(md5sum < "$work/run/fields.vtu" | cut -c1-32)" >> "$csv"
  done
done
python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = {}
for r in rows:
    by.setdefault((int(r["ranks"]), int(r["threads"])), []).append(r)
def median(key, config):
    return statistics.median(float(r[key]) for r in by[config])
for r in rows:
    r["ms_per_iteration"] = 1e3 * float(r["adr_s"]) / float(r["iterations"])
base = median("ms_per_iteration", (1, 2))
print("| ranks x threads | ADR iterations | ms per ADR iteration (median of %d) | speed vs 1 x 2 | wall s | peak MiB per rank |" % len(by[(1, 2)]))
print("|---|---|---|---|---|---|")
for config in sorted(by, key=lambda c: (c[0], -c[1])):
    ms = median("ms_per_iteration", config)
    print("| %d x %d | %s | %.2f | %.2f | %.1f | %s |" % (config[0], config[1], by[config][0]["iterations"], ms, base / ms,
          median("wall_s", config), by[config][0]["peak_mib_per_rank"]))
print("distinct fields.vtu over the %d runs: %d" % (len(rows), len(set(r["fields_md5"] for r in rows))))
PY
