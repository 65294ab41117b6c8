#!/usr/bin/env bash
# ends_under_mpirun.sh WORK MPIEXEC NP PDFE BAD_SCENE SCENE [ARGS...]
# doc/theory.md §18.6 (C12): under mpirun every end of a run is the serial
# one, on every rank, with pdfe's message once (mpirun adds lines of its own:
# pdfe's are counted):
#  - bad input (BAD_SCENE): exit 2, one line, nothing written;
#  - no convergence (SCENE ARGS, ADR limited to 300 iterations): exit 1, one
#    line, the complete set of outputs with status numerical_failure;
#  - SIGTERM to one rank, the last started, once SCENE ARGS has written a
#    frame: all ranks stop (a batch system signals every rank; one suffices):
#    exit 3, the complete set with status stopped, stopped_by SIGTERM.
set -u
work=$1 mpiexec=$2 np=$3 pdfe=$4 bad=$5
shift 5
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
fail() { echo "$*"; exit 1; }
count() { grep -c '^pdfe:' "$1"; }

"$mpiexec" -n "$np" "$pdfe" "$bad" --output "$work/bad" > /dev/null 2> "$work/bad.err"
got=$?
grep '^pdfe:' "$work/bad.err"
[ $got -eq 2 ] || fail "bad input: exit $got, expected 2"
[ "$(count "$work/bad.err")" -eq 1 ] || fail "bad input: $(count "$work/bad.err") lines of pdfe, expected 1"
[ ! -e "$work/bad" ] || fail "bad input: '$work/bad' was written"

"$mpiexec" -n "$np" "$pdfe" "$@" --set "Solver/Maximum iterations=300" --output "$work/nf" > "$work/nf.log" 2> "$work/nf.err"
got=$?
grep '^pdfe:' "$work/nf.err"
[ $got -eq 1 ] || fail "no convergence: exit $got, expected 1"
[ "$(count "$work/nf.err")" -eq 1 ] || fail "no convergence: $(count "$work/nf.err") lines of pdfe, expected 1"
grep -q '^pdfe: numerical failure: adr did not converge' "$work/nf.err" || fail "no convergence: not said"
"$here/check_end.sh" "$work/nf" numerical_failure 1 || exit 1

"$mpiexec" -n "$np" "$pdfe" "$@" --output "$work/term" > "$work/term.log" 2> "$work/term.err" &
launcher=$!
for _ in $(seq 1 600); do
  ls "$work"/term/frames/fields_*.vtu > /dev/null 2>&1 && break
  sleep 0.1
done
ranks=$(pgrep -P $launcher)
[ "$(echo $ranks | wc -w)" -eq "$np" ] || fail "SIGTERM: $(echo $ranks | wc -w) ranks running, expected $np"
kill -TERM $(echo $ranks | tr ' ' '\n' | sort -n | tail -1)
wait $launcher
got=$?
grep '^pdfe:' "$work/term.err"
[ $got -eq 3 ] || fail "SIGTERM: exit $got, expected 3"
[ "$(count "$work/term.err")" -eq 1 ] || fail "SIGTERM: $(count "$work/term.err") lines of pdfe, expected 1"
"$here/check_end.sh" "$work/term" stopped 1 || exit 1
cmake -DSUMMARY="$work/term/summary.json" "-DCHECKS=stopped_by==SIGTERM;ranks==$np" -P "$here/check_summary.cmake" || exit 1
echo "np = $np: bad input 2, no convergence 1, SIGTERM 3, each with one message and the serial set of files"
