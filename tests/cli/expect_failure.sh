#!/usr/bin/env bash
# expect_failure.sh STATUS REGEX OUTDIR COMMAND [ARGS...]
# Runs COMMAND and checks that it exits with STATUS, that its error output is
# one line matching the extended regular expression REGEX, and that OUTDIR
# was not created (bad input writes nothing).
set -u
status=$1 regex=$2 outdir=$3
shift 3
rm -rf "$outdir"
err=$("$@" 2>&1 >/dev/null)
got=$?
fail=0
if [ "$got" -ne "$status" ]; then echo "exit status $got, expected $status"; fail=1; fi
lines=$(printf '%s\n' "$err" | grep -c .)
if [ "$lines" -ne 1 ]; then echo "error output has $lines lines, expected 1"; fail=1; fi
if ! printf '%s' "$err" | grep -Eq -- "$regex"; then echo "error output does not match /$regex/"; fail=1; fi
if [ -e "$outdir" ]; then echo "'$outdir' was written"; fail=1; fi
echo "stderr: $err"
exit $fail
