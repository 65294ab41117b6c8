#!/usr/bin/env bash
# deb_package.sh BUILD WORK: packs BUILD with `cpack -G DEB`, unpacks the
# package into the scratch root WORK/root (as dpkg would install it, without
# touching the system), runs its pdfe --version, and builds and runs every
# example from the package's own copy (usr/share/doc/pdfe/examples) against
# the unpacked tree alone.
set -euo pipefail
build=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" > cpack.log 2>&1) ||
  { cat "$work/cpack.log"; echo "deb_package: cpack failed"; exit 1; }
deb=$(ls "$work"/pdfe_*.deb)
echo "deb_package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"
dpkg-deb --info "$deb" | grep -E "Package|Version|Depends|Architecture"
dpkg-deb -x "$deb" "$work/root"
version=$("$work/root/usr/bin/pdfe" --version)
echo "deb_package: the unpacked pdfe --version: $version"
[[ $version == pdfe\ * ]] || { echo "deb_package: unexpected --version output"; exit 1; }
for f in usr/include/pdfe/pd/model.h usr/include/pdfe/coupling/hybrid.h; do
  [ -f "$work/root/$f" ] || { echo "deb_package: $f is not in the package"; exit 1; }
done
examples=("$work"/root/usr/share/doc/pdfe/examples/step-*)
[ ${#examples[@]} -ge 4 ] || { echo "deb_package: the package holds ${#examples[@]} examples"; exit 1; }
for example in "${examples[@]}"; do
  name=$(basename "$example")
  "$here/build_example.sh" "$work/root/usr" "$example" "$work/$name" > "$work/$name.log" 2>&1 ||
    { cat "$work/$name.log"; echo "deb_package: $name failed against the package"; exit 1; }
  echo "deb_package: $name built against the package and ran: $(tail -1 "$work/$name.log")"
done
