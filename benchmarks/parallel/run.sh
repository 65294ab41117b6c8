#!/usr/bin/env bash
# P1 of doc/theory.md §18 on this machine, ADR part: the distributed ADR
# (pdfe_adr_ranks) on B1 at mesh level LEVEL (default 6: 224,092 particles),
# m = 3, ITERATIONS iterations (default 2000), as 1 rank x 1 thread, 1 rank x
# 2 threads and 2 ranks x 1 thread, REPEAT times each (default 3; the table
# takes the median). Writes results/p1_adr.csv and prints the table.
#   benchmarks/parallel/run.sh
#   LEVEL=4 ITERATIONS=500 REPEAT=1 benchmarks/parallel/run.sh     (a quick look)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD:-$here/../../build}
bin=$build/benchmarks/pdfe_adr_ranks
level=${LEVEL:-6} iterations=${ITERATIONS:-2000} repeat=${REPEAT:-3}
scene=$here/../b1_plate_hole_elastic/b1_locally_refined.prm
[ -x "$bin" ] || { echo "run.sh: no $bin (build first: make build)"; exit 1; }
# binding none: Open MPI binds each rank to one core by default, which would
# put 1 rank x 2 threads on one core
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMPI_MCA_hwloc_base_binding_policy=none
mkdir -p "$here/results"
csv=$here/results/p1_adr.csv
echo "ranks,threads,particles,iterations,ghosts,messages,setup_s,solve_s,ms_per_iteration,peak_mib_per_rank,fingerprint" > "$csv"
for k in $(seq "$repeat"); do
  for config in "1 1" "1 2" "2 1"; do
    set -- $config
    echo "run $k: $1 rank(s) x $2 thread(s)"
    mpiexec -n "$1" "$bin" "$scene" --set "Mesh/Global refinements=$level" --set "Peridynamics/Horizon factor=3" \
      --iterations "$iterations" --threads "$2" --csv "$csv"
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
base = median("ms_per_iteration", (1, 2))
print("| ranks x threads | ms per iteration (median of %d) | speed vs 1 x 2 | ghosts | halo messages per iteration | peak MiB per rank | fingerprint of u |" % len(by[(1, 2)]))
print("|---|---|---|---|---|---|---|")
for config in [(1, 1), (1, 2), (2, 1)]:
    rs = by[config]
    prints = sorted({r["fingerprint"] for r in rs})
    print("| %d x %d | %.2f | %.2f | %s | %s | %.0f | %s |" % (config[0], config[1], median("ms_per_iteration", config),
          base / median("ms_per_iteration", config), rs[0]["ghosts"], rs[0]["messages"], median("peak_mib_per_rank", config), " ".join(prints)))
PY
