#!/usr/bin/env bash
# Installs the Debian 12 packages BEDLOAD needs and fetches Debian's LAMMPS source package
# (for the headers liblammps-dev leaves out, and for the PLUGIN build). Idempotent: a
# package already installed, or a source tree already unpacked, is not fetched again.
# Root is needed only for apt-get; run as a user it uses sudo for that step alone.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
third="$here/third_party"

packages=(lammps liblammps-dev python3-lammps libeigen3-dev openmpi-bin libopenmpi-dev
  cmake g++ make libgtest-dev python3-numpy python3-scipy python3-matplotlib python3-pytest
  python3-pytest-timeout python3-mpi4py dpkg-dev xz-utils)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

srclist=/etc/apt/sources.list.d/bedload-src.sources
need_update=0
if [ ! -f "$srclist" ]; then
  $SUDO tee "$srclist" >/dev/null <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  need_update=1
fi
if [ ${#missing[@]} -gt 0 ] || [ $need_update -eq 1 ]; then
  $SUDO apt-get update -qq
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# Debian's LAMMPS source, the version that matches liblammps (29Sep2021, update 2).
mkdir -p "$third"
if ! ls -d "$third"/lammps-2*/src >/dev/null 2>&1; then
  (cd "$third" && apt-get source -qq lammps >/dev/null)
fi
ls -d "$third"/lammps-2*/ | head -n 1
