#!/usr/bin/env bash
# check_format.sh SOURCE CLANG_FORMAT [-i]: every .h and .cc of the source
# tree (not the build folders) against .clang-format; with -i, reformats them.
set -euo pipefail
source=$1 clang_format=$2
cd "$source"
mapfile -t files < <(find source include coupling tests benchmarks examples -name '*.cc' -o -name '*.h' | sort)
if [ "${3:-}" = -i ]; then
  "$clang_format" -i --style=file "${files[@]}"
  exit 0
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! "$clang_format" --dry-run --Werror --style=file "${files[@]}" 2> "$log"; then
  grep "error:" "$log" | cut -d: -f1 | sort -u | sed 's/^/  not formatted: /'
  echo "check_format: run 'make format' (clang-format -i with .clang-format)"
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
