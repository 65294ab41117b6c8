#!/usr/bin/env bash
# fuzz_findings.sh PDFE WORKDIR
# Every finding of the fuzz test (tests/data/fuzz/findings/*.prm) ends well
# now: the corrupt mesh files with exit 2 and one line naming the file (they
# hung, crashed or corrupted the heap inside deal.II's readers), the mesh whose
# y=max is a vertex with exit 0 (its default edge profile skipped).
set -u
pdfe=$1 work=$2
findings=$(dirname "$0")/../data/fuzz/findings
fail=0
for scene in "$findings"/*.prm; do
  name=$(basename "$scene" .prm)
  out=$work/out_finding_$name
  rm -rf "$out"
  err=$(timeout -s KILL 120 "$pdfe" "$scene" --output "$out" 2>&1 >/dev/null)
  got=$?
  expected=2
  [ "$name" = internal_error_edge_profile ] && expected=0
  lines=$(printf '%s\n' "$err" | grep -c .)
  echo "$name: exit $got, $lines line(s): $(printf '%s' "$err" | cut -c1-200)"
  if [ "$got" -ne "$expected" ]; then echo "  expected exit $expected"; fail=1; fi
  if [ "$expected" -eq 2 ] && { [ "$lines" -ne 1 ] || [ -e "$out" ]; }; then echo "  expected one line and nothing written"; fail=1; fi
done
exit $fail
