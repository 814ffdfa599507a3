#!/usr/bin/env bash
# Builds LAMMPS from a Debian source package (scripts/lammps-source.sh) in the BEDLOAD
# cache, outside the clone, keyed by LAMMPS version and build flags, so that a second run
# (or a second clone) only brings the build up to date. Prints the path of its lmp.
#
#   scripts/build-lammps.sh plugin installed|4Feb2025
#       LAMMPS with the PLUGIN and GRANULAR packages, as a shared library (PLUGIN needs it):
#       the LAMMPS that loads bedloadplugin.so with `plugin load`
#   scripts/build-lammps.sh intree installed|4Feb2025
#       LAMMPS with the style sources of src/USER-BEDLOAD copied into its src/ folder and
#       built as usual with LAMMPS's CMake: no BEDLOAD build system is involved, the styles
#       register through their FixStyle/PairStyle lines and bedload_compat.h detects the
#       LAMMPS version by itself
#
# The latest build of each kind is also linked as $cache/lammps-build/<version label>-<kind>
# (e.g. installed-plugin), where python/bedload finds it by default. About 4-5 minutes on
# 2 cores the first time.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
# shellcheck source=scripts/lib.sh
. "$here/lib.sh"

kind=${1:-}
label=${2:-installed}
case "$kind" in
  plugin) flags=(-DPKG_PLUGIN=on -DPKG_GRANULAR=on -DBUILD_SHARED_LIBS=on) ;;
  intree) flags=(-DPKG_GRANULAR=on -DCMAKE_CXX_FLAGS=-I/usr/include/eigen3) ;;
  *) die "usage: $0 plugin|intree installed|4Feb2025" ;;
esac
flags+=(-DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=on -DBUILD_OMP=off -DLAMMPS_SIZES=smallbig
  -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=on -DBUILD_TOOLS=off
  -DBUILD_DOC=off -DLAMMPS_EXCEPTIONS=off)

src=$("$here/lammps-source.sh" "$label")
version=$(basename "$src")
key=$(printf '%s\n' "$kind" "${flags[@]}" | sha1sum | cut -c1-10)
cache=$(bedload_cache)
build="$cache/lammps-build/$version/$kind-$key"
mkdir -p "$build"
cmake_src="$src/cmake"
if [ "$kind" = intree ]; then
  # a private copy of the tree (hard links: no extra space) with the package's current
  # sources copied in (copies, so that the unpacked source stays untouched)
  tree="$build/src-tree"
  if [ ! -d "$tree/src" ]; then
    rm -rf "$tree.tmp"
    cp -al "$src" "$tree.tmp"
    mv "$tree.tmp" "$tree"
  fi
  for f in "$tree"/src/.bedload-*; do    # sources the package no longer has
    [ -e "$f" ] || continue
    name=${f##*/.bedload-}
    [ -f "$repo/src/USER-BEDLOAD/$name" ] || rm -f "$tree/src/$name" "$f"
  done
  for f in "$repo"/src/USER-BEDLOAD/*.h "$repo"/src/USER-BEDLOAD/*.cpp; do
    name=$(basename "$f")
    if ! cmp -s "$f" "$tree/src/$name"; then
      rm -f "$tree/src/$name"
      cp "$f" "$tree/src/$name"
    fi
    : >"$tree/src/.bedload-$name"
  done
  cmake_src="$tree/cmake"
fi
log="$build/build.log"
# configured every time for the in-tree build: LAMMPS's CMake finds style sources by glob
if [ "$kind" = intree ] || [ ! -f "$build/obj/CMakeCache.txt" ]; then
  cmake -S "$cmake_src" -B "$build/obj" "${flags[@]}" >"$build/configure.log" 2>&1 ||
    { tail -40 "$build/configure.log" >&2; die "configuring LAMMPS failed ($build/configure.log)"; }
fi
cmake --build "$build/obj" -j "$(build_jobs)" >"$log" 2>&1 ||
  { tail -40 "$log" >&2; die "building LAMMPS failed ($log)"; }
ln -sfn "$build/obj" "$cache/lammps-build/$label-$kind"
echo "$build/obj/lmp"
