#!/usr/bin/env bash
# stop_in_any_phase.sh OUTDIR FRACTURE DELAYS COMMAND [ARGS...]
# Sends SIGTERM after each of the DELAYS (seconds after pdfe's first line, comma-separated: set-up,
# FE reference, a solve, a protocol, whichever phase the run is in then) and
# expects exit status 3 with the complete set of outputs (check_end.sh), or
# 0 if the run ended before the signal.
set -u
outdir=$1 fracture=$2 delays=$3
shift 3
for delay in ${delays//,/ }; do
  rm -rf "$outdir"
  "$@" > "$outdir.log" 2>&1 &
  pid=$!
  # the delays count from pdfe's first line: before it, the shared libraries
  # are still loading (seconds on a busy machine) and no handler is installed
  for _ in $(seq 300); do [ -s "$outdir.log" ] && break; sleep 0.1; done
  sleep "$delay"
  kill -TERM $pid 2>/dev/null
  wait $pid
  got=$?
  echo "SIGTERM after $delay s: exit $got; $(grep -h '"exit_reason"' "$outdir/summary.json" 2>/dev/null)"
  tail -2 "$outdir.log"
  case $got in
    3) "$(dirname "$0")/check_end.sh" "$outdir" stopped "$fracture" || exit 1
       grep -q "stopped by SIGTERM" "$outdir.log" || { echo "the log does not say it stopped"; exit 1; } ;;
    0) "$(dirname "$0")/check_end.sh" "$outdir" done "$fracture" ||
       "$(dirname "$0")/check_end.sh" "$outdir" specimen_failed "$fracture" || exit 1 ;;
    *) echo "exit status $got after SIGTERM at $delay s"; exit 1 ;;
  esac
done
