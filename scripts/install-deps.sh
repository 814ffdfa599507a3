#!/usr/bin/env bash
# Installs the Debian packages BEDLOAD needs, then fetches Debian's LAMMPS source package
# matching the installed liblammps (for the headers liblammps-dev leaves out) into the
# BEDLOAD cache (scripts/lammps-source.sh; no root, /etc/apt untouched) and prints its path.
#
# apt-get runs only when a package is missing, as root or through sudo; nothing is written
# to /etc/apt. On a system without apt, or without the right to install, it says what is
# missing: build against your own LAMMPS instead (README, "Build against your own LAMMPS").
#
#   scripts/install-deps.sh          what the build, the main job and the tests need
#   scripts/install-deps.sh --lint   and the lint step's tools (scripts/lint.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=scripts/lib.sh
. "$here/lib.sh"

packages=(lammps liblammps-dev python3-lammps libeigen3-dev openmpi-bin libopenmpi-dev
  cmake g++ make libgtest-dev python3-numpy python3-scipy python3-matplotlib python3-pytest
  python3-pytest-timeout python3-pytest-xdist python3-mpi4py python3-setuptools python3-venv
  python3-pip python3-wheel python3-tqdm dpkg-dev xz-utils)
case "${1:-}" in
  "") ;;
  --lint) packages+=(clang-format clang-tidy cppcheck git) ;;
  *) die "usage: $0 [--lint]" ;;
esac

command -v dpkg-query >/dev/null ||
  die "not a Debian system (no dpkg-query). BEDLOAD needs: a LAMMPS with PLUGIN (or its source
tree), CMake >= 3.16, a C++17 compiler, MPI, Eigen 3; see README, 'Build against your own LAMMPS'"

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  command -v apt-get >/dev/null || die "missing ${missing[*]}, and there is no apt-get to install them"
  SUDO=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null ||
      die "missing ${missing[*]}: run as root (or with sudo):
  apt-get update && apt-get install ${missing[*]}"
    SUDO=(sudo)
  fi
  echo "install-deps: installing ${missing[*]}" >&2
  "${SUDO[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# earlier versions of this script left a deb-src entry behind; it is not needed any more
old_entry=/etc/apt/sources.list.d/bedload-src.sources
[ ! -f "$old_entry" ] || echo "install-deps: $old_entry (written by an earlier BEDLOAD) is no longer used; remove it with: sudo rm $old_entry" >&2

"$here/lammps-source.sh" installed
