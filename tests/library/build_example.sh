#!/usr/bin/env bash
# build_example.sh PREFIX EXAMPLE WORK [RUNNER...]: configures the example
# folder EXAMPLE as an outside project against the pdfe installed in PREFIX
# (find_package(pdfe), nothing of the source tree), builds it in WORK and
# runs it (under RUNNER, e.g. mpiexec -np 2, if given) in WORK. BUILD_TYPE
# (default Release) is the example's CMAKE_BUILD_TYPE; whatever it is, the
# program must load one deal.II library, the one pdfe was built with.
set -euo pipefail
prefix=$1 example=$2 work=$3
shift 3
name=$(basename "$example")
rm -rf "$work"
cmake -S "$example" -B "$work" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" > "$work.configure.log" 2>&1 ||
  { cat "$work.configure.log"; echo "build_example: configuring $name against $prefix failed"; exit 1; }
cmake --build "$work" -j 2 > "$work.build.log" 2>&1 ||
  { cat "$work.build.log"; echo "build_example: building $name failed"; exit 1; }
if grep -q "warning:" "$work.build.log"; then
  cat "$work.build.log"; echo "build_example: $name builds with warnings"; exit 1
fi
cd "$work"
deal_ii=$(ldd "./$name" | grep -c "libdeal\.ii" || true)
if [ "$deal_ii" != 1 ]; then
  ldd "./$name" | grep "libdeal\.ii"
  echo "build_example: $name (${BUILD_TYPE:-Release}) loads $deal_ii deal.II libraries"
  exit 1
fi
exec "$@" "./$name"
