#!/bin/bash
# benchmarks/memory/tools/build.sh LIBDIR [OUTDIR]
# Builds the probes (README, "How the per-array figures were obtained") against
# LIBDIR/libpdfe_core.so and this checkout's headers (they must be the headers
# the library was built from), deal.II 9.4 and Trilinos of the system.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lib=$(cd "$1" && pwd)
out=${2:-$here}
root=$here/../../..
inc="-isystem /usr/lib/x86_64-linux-gnu/openmpi/include -isystem /usr/lib/x86_64-linux-gnu/openmpi/include/openmpi
     -isystem /usr/include/trilinos -isystem /usr/include/hdf5/openmpi -isystem /usr/include/scotch
     -isystem /usr/include/suitesparse -isystem /usr/include/petsc -isystem /usr/include/opencascade
     -isystem /usr/include/slepc -isystem /usr/include/eigen3"
libs="-ldeal.ii -L/usr/lib/x86_64-linux-gnu/openmpi/lib -lmpi -ltbb -ltrilinos_teuchoscomm -ltrilinos_teuchoscore"
for p in probe_mesh probe_model probe_implicit; do
  extra=
  [ $p = probe_mesh ] || extra="-I$root/include -I$root/coupling/include -L$lib -lpdfe_core -Wl,-rpath,$lib"
  [ $p = probe_implicit ] && extra="$extra -ltrilinos_ml -ltrilinos_epetra -ltrilinos_aztecoo"
  # shellcheck disable=SC2086
  nice g++ -O2 -std=c++17 -DNDEBUG -DOMPI_SKIP_MPICXX -DBOOST_NO_AUTO_PTR $inc "$here/$p.cc" -o "$out/$p" $extra $libs
done
