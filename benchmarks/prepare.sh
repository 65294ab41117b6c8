# Sourced by a benchmark's run.sh (bash) after `set -euo pipefail`:
#   source "$(dirname "$0")/../prepare.sh" PATTERN...
# installs the Debian packages that are missing, builds pdfe (Release) into
# BUILD (default build/), and sets `here` (the benchmark's folder), `root`,
# `pdfe` and `results` (here/results, emptied, with a .gitignore that keeps
# table.md, the logs and PATTERN...), and
#   value RUN KEY
# which prints the entry KEY of results/RUN/summary.json.
here=$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)
root=$(cd "$here/../.." && pwd)
"$root/scripts/install-dependencies"
build=${BUILD:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target pdfe -j"$(nproc)"
pdfe=$build/pdfe
results=$here/results
rm -rf "$results"
mkdir -p "$results"
{
  printf '*\n!.gitignore\n!table.md\n!*.log\n!*/\n'
  for pattern in "$@"; do printf '!%s\n' "$pattern"; done
} > "$results/.gitignore"
value() { grep -o "\"$2\": [^,}]*" "$results/$1/summary.json" | head -1 | sed 's/.*: //; s/"//g'; }
