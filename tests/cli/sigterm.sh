#!/usr/bin/env bash
# sigterm.sh OUTDIR COMMAND [ARGS...]
# Starts a long pdfe run, sends SIGTERM once it has written its first frame,
# and expects exit status 3 with a valid summary (stopped_by = SIGTERM) and the
# frames written so far listed in fields.pvd.
set -u
outdir=$1
shift
rm -rf "$outdir"
"$@" > "$outdir.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  ls "$outdir"/frames/fields_*.vtu > /dev/null 2>&1 && break
  sleep 0.1
done
kill -TERM $pid
wait $pid
got=$?
tail -3 "$outdir.log"
[ $got -eq 3 ] || { echo "exit status $got, expected 3"; exit 1; }
# parses the JSON and checks the keys
cmake -DSUMMARY="$outdir/summary.json" "-DCHECKS=stopped_by==SIGTERM;converged==false;load_steps>0" \
  -P "$(dirname "$0")/check_summary.cmake" || exit 1
n=$(ls "$outdir"/frames/fields_*.vtu | wc -l)
m=$(grep -c 'file=' "$outdir/fields.pvd")
[ "$n" -ge 1 ] && [ "$n" -eq "$m" ] || { echo "$n frames, $m in fields.pvd"; exit 1; }
echo "stopped by SIGTERM with $n frames"
