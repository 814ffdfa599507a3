#!/usr/bin/env bash
# Builds LAMMPS with the BEDLOAD styles in-tree: the style sources of src/USER-BEDLOAD are
# copied into a copy of Debian's LAMMPS source (hard links, no extra space) and LAMMPS is
# built as usual with CMake, into third_party/lammps-intree-build/lmp. No BEDLOAD build
# system is involved: the styles register through their FixStyle lines, and
# bedload_compat.h detects the LAMMPS version by itself. Idempotent; about 3 minutes on
# 2 cores the first time.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
src=$(ls -d "$here"/third_party/lammps-2*/ | head -n 1)
tree="$here/third_party/lammps-intree-src"
build="$here/third_party/lammps-intree-build"
if [ ! -d "$tree/src" ]; then
  cp -al "$src" "$tree.tmp"
  mv "$tree.tmp" "$tree"
fi
# the package's current sources (copies, so that the Debian tree stays untouched)
for f in "$here"/src/USER-BEDLOAD/*.h "$here"/src/USER-BEDLOAD/*.cpp; do
  rm -f "$tree/src/$(basename "$f")"
  cp "$f" "$tree/src/"
done
# configured every time: LAMMPS's CMake finds the style sources (and new ones) by glob
cmake -S "$tree/cmake" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=on -DBUILD_OMP=off \
  -DCMAKE_CXX_FLAGS="-I/usr/include/eigen3" -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off \
  -DWITH_GZIP=on -DBUILD_TOOLS=off -DBUILD_DOC=off >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" >"$build.build.log" 2>&1 || { tail -50 "$build.build.log"; exit 1; }
echo "$build/lmp"
