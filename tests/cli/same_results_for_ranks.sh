#!/usr/bin/env bash
# same_results_for_ranks.sh WORK MPIEXEC "NP..." PDFE SCENE [ARGS...]
# doc/theory.md §18.6: runs the scene with pdfe alone (one process, one
# thread), then under MPIEXEC on each NP of the list (one thread per rank).
# Every result file must be the same bytes: the fields, the FE reference, the
# load history, the crack path, the damage maps, every frame, the XDMF
# index (not the HDF5 file: two serial runs already differ in its bytes), the edge
# profiles; and summary.json the same but for the timings and the ranks.
set -u
work=$1 mpiexec=$2 nps=$3 pdfe=$4
shift 4
rm -rf "$work" && mkdir -p "$work"
"$pdfe" "$@" --threads 1 --output "$work/serial" > "$work/serial.log" 2>&1
serial=$?
[ $serial -le 1 ] || { echo "serial run: exit $serial"; tail -3 "$work/serial.log"; exit 1; }
[ -s "$work/serial/summary.json" ] || { echo "serial run: no summary.json"; exit 1; }
files=$(cd "$work/serial" && ls *.vtu *.xdmf *.csv frames/*.vtu 2>/dev/null)
strip() { grep -vE '"(ranks|peak_memory_mib|wall_seconds|[a-z_]*_seconds|bond_evaluations_per_second)"' "$1"; }
for np in $nps; do
  "$mpiexec" -n "$np" "$pdfe" "$@" --output "$work/np$np" > "$work/np$np.log" 2>&1
  got=$?
  [ $got -eq $serial ] || { echo "np = $np: exit $got, serial $serial"; tail -3 "$work/np$np.log"; exit 1; }
  for f in $files; do
    cmp "$work/serial/$f" "$work/np$np/$f" || { echo "np = $np: $f differs from the serial run's"; exit 1; }
  done
  diff <(strip "$work/serial/summary.json") <(strip "$work/np$np/summary.json") ||
    { echo "np = $np: summary.json differs from the serial run's"; exit 1; }
  grep -q "\"ranks\": $np" "$work/np$np/summary.json" || { echo "np = $np: summary.json does not say so"; exit 1; }
done
echo "np = 1 (pdfe alone), $nps: the same $(echo $files | wc -w) result files and summary; $(grep -h '"iterations"' "$work/serial/summary.json")"
