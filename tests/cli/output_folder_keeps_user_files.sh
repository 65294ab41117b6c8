#!/usr/bin/env bash
# output_folder_keeps_user_files.sh PDFE WORK SMALL FRACTURE
# pdfe removes only what a pdfe run wrote in its output folder (the list in
# .pdfe-manifest, doc/theory.md §13): files of the user's next to its own
# stay, through a run and a rerun, also with `--output .`; a file of the
# user's where pdfe would write (checkpoint.h5, frames/fields_00001.vtu) is
# refused in one line, exit 2, with nothing written; a rerun removes the
# frames and maps the previous run wrote and no more; the list names every
# file a run wrote.
# Before the fix (45ec74c) the first check failed: `pdfe small.prm --output X`
# deleted X/frames/photo.jpg and X/checkpoint.h5 and exited 0.
set -u
pdfe=$1 work=$2 small=$3 fracture=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# files of the user's next to pdfe's: kept through a run and a rerun
mkdir -p "$work/x/frames"
echo photo > "$work/x/frames/photo.jpg"
echo notes > "$work/x/notes.txt"
for run in 1 2; do
  "$pdfe" "$small" --output "$work/x" > "$work/x.log" 2>&1 || fail "run $run into a folder with the user's files: exit $?"
  [ "$(cat "$work/x/frames/photo.jpg" 2>/dev/null)" = photo ] || fail "run $run removed frames/photo.jpg"
  [ "$(cat "$work/x/notes.txt" 2>/dev/null)" = notes ] || fail "run $run removed notes.txt"
done

# a file of the user's at one of pdfe's names: refused before anything is written
for name in checkpoint.h5 frames/fields_00001.vtu summary.json; do
  rm -rf "$work/y" && mkdir -p "$work/y/frames"
  echo mine > "$work/y/$name"
  "$pdfe" "$small" --output "$work/y" > /dev/null 2> "$work/y.err"; status=$?
  [ $status -eq 2 ] || fail "a user's $name: exit $status, expected 2"
  [ "$(wc -l < "$work/y.err")" -eq 1 ] || fail "a user's $name: not one line: $(cat "$work/y.err")"
  grep -q "holds '$name', which no pdfe run wrote there" "$work/y.err" || fail "a user's $name: $(cat "$work/y.err")"
  [ "$(cat "$work/y/$name")" = mine ] || fail "the user's $name was changed"
  [ "$(cd "$work/y" && find . -type f | sort | tr '\n' ' ')" = "./$name " ] || fail "something was written next to $name: $(ls -A "$work/y")"
done
echo "a user's checkpoint.h5, frames/fields_00001.vtu, summary.json: refused in one line: $(cat "$work/y.err")"

# --output . in a folder of the user's
mkdir -p "$work/here" && echo 1,2 > "$work/here/data.csv" && echo 'echo hi' > "$work/here/run.sh"
for run in 1 2; do
  (cd "$work/here" && "$pdfe" "$small" --output . > ../here.log 2>&1) || fail "--output . run $run: exit $?"
done
[ "$(cat "$work/here/data.csv")" = 1,2 ] && [ "$(cat "$work/here/run.sh")" = 'echo hi' ] || fail "--output . removed the user's files"

# a rerun removes what the previous run wrote (6 frames, maps at 0.5 and 1)
# and no more: with 3 steps and one map, the frames 4-6 and the map at 0.5 go
f="$work/f"
mkdir -p "$f/frames" && echo photo > "$f/frames/photo.jpg" && echo notes > "$f/notes.txt"
"$pdfe" "$fracture" --output "$f" > "$f.log" 2>&1 || fail "fracture run: exit $?"
[ -e "$f/frames/fields_00006.vtu" ] && [ -e "$f/damage_map_f0.5.csv" ] || fail "the fracture run lacks its frames or maps"
# the list names every file the run wrote, and nothing of the user's
listed=$(grep -v '^#' "$f/.pdfe-manifest" | sort | tr '\n' ' ')
present=$(cd "$f" && find . -type f ! -name .pdfe.lock ! -name .pdfe-manifest ! -name photo.jpg ! -name notes.txt | sed 's|^\./||' | sort | tr '\n' ' ')
[ "$listed" = "$present" ] || fail "the manifest lists '$listed', the folder has '$present'"
# a list edited to name the user's file removes it no more than before
echo notes.txt >> "$f/.pdfe-manifest"
"$pdfe" "$fracture" --set "Loading/Load steps=3" --set "Output/Damage maps=1" --output "$f" > "$f.log" 2>&1 || fail "fracture rerun: exit $?"
for gone in frames/fields_00004.vtu frames/fields_00006.vtu damage_map_f0.5.csv; do
  [ ! -e "$f/$gone" ] || fail "the rerun left $gone of the previous run"
done
[ -e "$f/frames/fields_00003.vtu" ] && [ -e "$f/damage_map_f1.csv" ] || fail "the rerun lacks its own frames or maps"
[ "$(cat "$f/frames/photo.jpg")" = photo ] && [ "$(cat "$f/notes.txt")" = notes ] || fail "the rerun removed the user's files"
echo "user files kept through runs, reruns and --output .; a rerun removed the 3 frames and the map of the previous run, and nothing else"
