#!/usr/bin/env bash
# clean_end.sh OUTDIR COMMAND [ARGS...]
# A hard case must end cleanly: exit status 0 (done) or 1 (stopped with a
# numerical-failure message), never a crash; summary.json present, without
# NaN or Inf; on status 1 the summary names the cause ("failure").
set -u
outdir=$1
shift
rm -rf "$outdir"
"$@" > "$outdir.log" 2>&1
got=$?
tail -5 "$outdir.log"
case $got in
  0|1) ;;
  *) echo "exit status $got: not a clean end"; exit 1 ;;
esac
[ -s "$outdir/summary.json" ] || { echo "no summary.json"; exit 1; }
if grep -qiE '(^|[^a-z])(nan|inf)([^a-z]|$)' "$outdir/summary.json"; then
  echo "NaN or Inf in summary.json"; exit 1
fi
if [ $got -eq 1 ]; then
  grep -q '"failure"' "$outdir/summary.json" || { echo "status 1 without a failure message"; exit 1; }
  grep '"failure"' "$outdir/summary.json"
fi
exit 0
