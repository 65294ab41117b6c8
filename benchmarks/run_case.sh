# Sourced by the fracture benchmarks' run.sh (bash): `here` (the benchmark's
# folder), `pdfe` (PDFE or build/pdfe), `out` (results/, created) and
#   run_case CASE ARGS...
# which runs pdfe ARGS --output results/CASE > results/CASE.log (with
# --threads THREADS when THREADS is set; else pdfe uses every core) and sets
# `status` (the exit status) and `seconds` (the wall time); on a failure it
# prints the log's last line.
here=$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)
pdfe=${PDFE:-$here/../../build/pdfe}
out=$here/results
mkdir -p "$out"

run_case() {
  local case=$1 start
  shift
  start=$(date +%s.%N)
  "$pdfe" "$@" ${THREADS:+--threads "$THREADS"} --output "$out/$case" > "$out/$case.log" 2>&1
  status=$?
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  [ "$status" -ne 0 ] && tail -n 1 "$out/$case.log"
  return 0
}
