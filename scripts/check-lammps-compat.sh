#!/usr/bin/env bash
# Builds bedloadplugin.so against the LAMMPS 4Feb2025 source of Debian 13 (trixie), and
# compiles bedload_compat.h's helpers against it, to check that the style sources are not
# tied to 29Sep2021. Needs network access to Debian's archive (a trixie deb-src entry is
# added for the download and removed after). Not part of ./bedload.sh test: a ~130 MB
# download. Usage: scripts/check-lammps-compat.sh [workdir]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-/tmp/bedload-compat}
mkdir -p "$work"
if [ ! -f "$work/lammps-4Feb2025/src/version.h" ]; then
  if ! ls "$work"/lammps_20250204*.orig.tar.xz >/dev/null 2>&1; then
    list=/etc/apt/sources.list.d/bedload-trixie-src.sources
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: trixie\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' >"$list"
    apt-get update -qq
    # the .dsc may 404; the orig tarball is what we need
    (cd "$work" && apt-get source --download-only lammps=20250204+dfsg.1-2 || true)
    rm -f "$list"
    apt-get update -qq
  fi
  tar xJf "$work"/lammps_20250204*.orig.tar.xz -C "$work" --wildcards '*/src/*.h' '*/src/fmt/*'
fi
src="$work/lammps-4Feb2025"
cmake -S "$repo" -B "$work/build" -DBEDLOAD_WITH_INSTALLED_LAMMPS=OFF -DBEDLOAD_WITH_TESTS=OFF \
  -DBEDLOAD_PLUGIN_LAMMPS_SOURCE="$src" >/dev/null
cmake --build "$work/build" -j "$(nproc)"
# the compat helpers, compiled against the new API (BEDLOAD_LAMMPS_NEW_API) and detected
# without a version define as an in-tree build would
for define in -DBEDLOAD_LAMMPS_VERSION=20250204 ""; do
  printf '#include "bedload_compat.h"\nLAMMPS_NS::Fix *probe(LAMMPS_NS::Modify *m) { return BEDLOAD::find_fix_by_id(m, "x"); }\nstatic_assert(BEDLOAD_LAMMPS_NEW_API, "expected the new API");\n' |
    g++ -std=c++17 -fsyntax-only $define -DLAMMPS_SMALLBIG -I"$repo/src/USER-BEDLOAD" -I"$src/src" \
      $(mpicxx --showme:compile) -x c++ -
done
echo "compat check: bedloadplugin.so and bedload_compat.h build against LAMMPS 4Feb2025"
