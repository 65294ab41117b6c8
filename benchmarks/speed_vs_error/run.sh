#!/usr/bin/env bash
# Regenerates benchmarks/speed_vs_error/results/ from scratch (about 15 minutes
# on 2 cores): builds pdfe (Release) if needed, then runs the whole ladder.
# Extra arguments go to pdfe_speed_vs_error (e.g. --levels 2,3,4 --reference-level 5).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
"$root/scripts/install-dependencies"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$root/build" --target pdfe_speed_vs_error -j"$(nproc)"
rm -rf "$here/results"
cd "$here"
"$root/build/benchmarks/pdfe_speed_vs_error" --output results "$@" | tee results/../run.log
mv run.log results/run.log
