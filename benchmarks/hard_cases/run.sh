#!/usr/bin/env bash
# Runs the hard cases H1-H6 (each meant to take well under a minute on 2 cores).
#   benchmarks/hard_cases/run.sh                       (after `make build`)
#   PDFE=/path/to/pdfe benchmarks/hard_cases/run.sh
# Each case writes results/<case>/ and results/<case>.log; results/runs.csv lists
# the exit status, the wall time and the last line of the log (the stop message).
# Every case must end cleanly: converged (status 0) or a clear message naming the
# cause; status > 128 (a signal) or NaN/Inf in the log is a failure.
set -u
here=$(cd "$(dirname "$0")" && pwd)
pdfe=${PDFE:-$here/../../build/pdfe}
out=$here/results
mkdir -p "$out"

csv=$out/runs.csv
echo "case,status,seconds,nan_or_inf,last_line" > "$csv"
for scene in "$here"/h*.prm; do
  case=$(basename "$scene" .prm)
  echo "$case"
  start=$(date +%s.%N)
  timeout 600 "$pdfe" "$scene" --output "$out/$case" > "$out/$case.log" 2>&1
  status=$?
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  nan=$(grep -ciE '\b(nan|inf)\b' "$out/$case.log")
  last=$(grep -v '^\s*$' "$out/$case.log" | grep -v '^[|+]' | tail -n 1 | tr ',' ';')
  echo "  status $status, $seconds s: $last"
  echo "$case,$status,$seconds,$nan,\"$last\"" >> "$csv"
done
