#!/usr/bin/env bash
# step_1_on_ranks.sh PREFIX EXAMPLE WORK MPIEXEC NP_FLAG: builds step-1
# against PREFIX, runs it on 1 rank and under MPIEXEC on 2, and compares:
# the ADR lines must be equal (the distributed ADR is bitwise serial), the
# PD-against-FE difference equal to 1e-6 relative (the FE solve over the
# ranks agrees with one rank's to its CG tolerance, 1e-10).
set -euo pipefail
prefix=$1 example=$2 work=$3 mpiexec=$4 np_flag=$5
here=$(cd "$(dirname "$0")" && pwd)
DEAL_II_NUM_THREADS=1 "$here/build_example.sh" "$prefix" "$example" "$work" > "$work.1.txt"
(cd "$work" && "$mpiexec" "$np_flag" 2 ./step-1 > "$work.2.txt")
cat "$work.2.txt"
adr1=$(grep "^ADR:" "$work.1.txt") adr2=$(grep "^ADR:" "$work.2.txt")
[ "$adr1" = "$adr2" ] || { echo "step_1_on_ranks: 1 rank '$adr1', 2 ranks '$adr2'"; exit 1; }
e1=$(awk '/relative L2 difference/ { print $NF }' "$work.1.txt")
e2=$(awk '/relative L2 difference/ { print $NF }' "$work.2.txt")
awk -v a="$e1" -v b="$e2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a > 0 && d <= 1e-6 * a) }' ||
  { echo "step_1_on_ranks: the error is $e1 on 1 rank, $e2 on 2"; exit 1; }
echo "step_1_on_ranks: the same ADR on 1 and 2 ranks; the error $e1 and $e2"
