#!/usr/bin/env bash
# run_and_check.sh STATUS OUTDIR "CHECKS" "FILES" COMMAND [ARGS...]
# Runs COMMAND (a pdfe run writing into OUTDIR), expects exit status STATUS,
# that every file of the space-separated FILES exists in OUTDIR, then checks
# OUTDIR/summary.json with check_summary.cmake.
set -u
status=$1 outdir=$2 checks=$3 files=$4
shift 4
rm -rf "$outdir"
"$@"
got=$?
[ "$got" -eq "$status" ] || { echo "exit status $got, expected $status"; exit 1; }
for f in $files; do
  [ -s "$outdir/$f" ] || { echo "missing or empty: $outdir/$f"; exit 1; }
done
exec cmake -DSUMMARY="$outdir/summary.json" "-DCHECKS=$checks" -P "$(dirname "$0")/check_summary.cmake"
