#!/usr/bin/env bash
# same_fields_for_threads.sh WORKDIR PDFE SCENE [ARGS...]
# Runs the scene with 1 and with 2 threads: the field files must be identical.
set -u
work=$1 pdfe=$2
shift 2
rm -rf "$work/threads1" "$work/threads2"
"$pdfe" "$@" --threads 1 --output "$work/threads1" > /dev/null || exit 1
"$pdfe" "$@" --threads 2 --output "$work/threads2" > /dev/null || exit 1
# the fields, and the FE reference, edge profile, load history, damage map
# and frames where the scene has them (SAME_FILES: only these)
files=${SAME_FILES:-"fields.vtu fe_reference.vtu profile_y_max.csv load_steps.csv damage_map_final.csv"}
[ -n "${SAME_FILES:-}" ] || [ -s "$work/threads1/fields.vtu" ] || { echo "no fields.vtu"; exit 1; }
[ -d "$work/threads1/frames" ] && files="$files $(cd "$work/threads1" && ls frames/*.vtu)"
for f in $files; do
  [ -e "$work/threads1/$f" ] || continue
  cmp "$work/threads1/$f" "$work/threads2/$f" || { echo "$f differs between 1 and 2 threads"; exit 1; }
done
grep -h '"threads"\|"iterations"' "$work/threads1/summary.json" "$work/threads2/summary.json"
