#!/usr/bin/env bash
# restart_matches.sh WORK STEP COMMAND [ARGS...]
# Runs COMMAND (a pdfe run, `--output DIR` appended) uninterrupted into WORK/full,
# then stopped after STEP load steps into WORK/part (exit 3, a checkpoint),
# then `pdfe --restart WORK/part`; the restarted run must end with the same
# load history, the same final fields and frames (bytes) and the same summary
# (less the timings) as the uninterrupted one.
# LAUNCHER and RESTART_LAUNCHER (say "mpiexec -n 2"), when set, start the
# stopped run and the restart: the uninterrupted run is always pdfe alone.
set -u
launcher=${LAUNCHER:-} restart_launcher=${RESTART_LAUNCHER:-}
work=$1 step=$2 pdfe=$3
shift 2
rm -rf "$work" && mkdir -p "$work"
"$@" --output "$work/full" > "$work/full.log" 2>&1; full=$?
$launcher "$@" --output "$work/part" --stop-after "$step" > "$work/part.log" 2>&1; part=$?
[ $part -eq 3 ] || { echo "stopped run: exit $part, expected 3"; tail -3 "$work/part.log"; exit 1; }
[ -s "$work/part/checkpoint.h5" ] || { echo "no checkpoint.h5"; exit 1; }
$restart_launcher "$pdfe" --restart "$work/part" > "$work/restart.log" 2>&1; restarted=$?
tail -2 "$work/restart.log"
[ $restarted -eq $full ] || { echo "exit $restarted after the restart, $full uninterrupted"; exit 1; }
for f in load_steps.csv fields.vtu crack_path.csv damage_map_final.csv $(cd "$work/full" && ls frames/*.vtu); do
  cmp "$work/full/$f" "$work/part/$f" || { echo "$f differs"; exit 1; }
done
strip() { grep -vE '"(ranks|peak_memory_mib|wall_seconds|solver_setup_seconds|solver_solve_seconds|bond_evaluations_per_second|fe_seconds|fe_setup_seconds|fe_assembly_seconds|fe_solve_seconds|fe_amg_setup_seconds)"' "$1"; }
diff <(strip "$work/full/summary.json") <(strip "$work/part/summary.json") || { echo "summary.json differs"; exit 1; }
echo "restart after step $step: the same history, fields, frames and summary ($(wc -l < "$work/full/load_steps.csv") rows)"
