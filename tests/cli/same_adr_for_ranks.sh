#!/bin/sh
# same_adr_for_ranks.sh MPIEXEC BIN SCENE ARGS...: C6/C7 of doc/theory.md §18.4
# at the library level. pdfe_adr_ranks runs ADR on the scene as 1 rank x 2
# threads, 2 ranks x 1 thread and 3 ranks x 1 thread; the fingerprints of
# the displacements (an exact weighted sum, doc/theory.md §18.2) must be the
# same bits.
set -u
mpiexec=$1 bin=$2
shift 2
prints=""
for config in "1 2" "2 1" "3 1"; do
  set -- $config "$@"
  ranks=$1 threads=$2
  shift 2
  line=$("$mpiexec" -n "$ranks" "$bin" "$@" --threads "$threads" | grep "fingerprint of u") || { echo "$ranks x $threads: failed"; exit 1; }
  echo "$ranks rank(s) x $threads thread(s): $line"
  prints="$prints $(echo "$line" | awk '{print $4}')"
done
[ "$(echo $prints | tr ' ' '\n' | sort -u | wc -l)" -eq 1 ] || { echo "the fingerprints differ"; exit 1; }
