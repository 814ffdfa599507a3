#!/usr/bin/env bash
# Builds LAMMPS from Debian's source package (the same 29Sep2021 source as liblammps) with
# the PLUGIN and GRANULAR packages, into third_party/lammps-plugin-build/lmp. This is the
# LAMMPS that loads bedloadplugin.so with `plugin load`. Idempotent: an existing build is
# only brought up to date. About 4 minutes on 2 cores the first time. PLUGIN needs LAMMPS
# as a shared library (plugin load is ignored otherwise).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
src=$(ls -d "$here"/third_party/lammps-2*/ | head -n 1)
build="$here/third_party/lammps-plugin-build"
jobs=$(nproc)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$src/cmake" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off \
    -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=on \
    -DBUILD_TOOLS=off -DBUILD_DOC=off -DLAMMPS_EXCEPTIONS=off >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
fi
cmake --build "$build" -j "$jobs" >"$build.build.log" 2>&1 || { tail -50 "$build.build.log"; exit 1; }
echo "$build/lmp"
