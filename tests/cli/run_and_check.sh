#!/usr/bin/env bash
# run_and_check.sh OUTDIR "CHECKS" COMMAND [ARGS...]
# Runs COMMAND (a pdfe run writing into OUTDIR), expects exit status 0, then
# checks OUTDIR/summary.json with check_summary.cmake.
set -u
outdir=$1 checks=$2
shift 2
rm -rf "$outdir"
"$@" || { echo "exit status $?"; exit 1; }
exec cmake -DSUMMARY="$outdir/summary.json" "-DCHECKS=$checks" -P "$(dirname "$0")/check_summary.cmake"
