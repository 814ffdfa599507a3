#!/usr/bin/env bash
# Fetches and unpacks a Debian LAMMPS source package into the BEDLOAD cache (outside the
# clone) and prints the path of the unpacked tree. No root needed and /etc/apt is never
# touched: apt runs with a private source list, lists and cache under the cache folder.
#
#   scripts/lammps-source.sh installed   the source of the installed liblammps-dev (on
#                                        Debian 12: 29Sep2021 update 2), from the release
#                                        this system runs, patches applied
#   scripts/lammps-source.sh 4Feb2025    LAMMPS 4Feb2025 (Debian 13 trixie's
#                                        20250204+dfsg.1-2), the upstream tarball
#
# The archive is the one this system's apt sources already name for Debian (no host is
# written here). Cache: $BEDLOAD_CACHE, default ${XDG_CACHE_HOME:-~/.cache}/bedload.
# Idempotent: a tree already unpacked is printed at once.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=scripts/lib.sh
. "$here/lib.sh"

which=${1:-installed}
case "$which" in
  installed)
    command -v dpkg-query >/dev/null || die "no dpkg: not a Debian system; build against your own LAMMPS with -DLAMMPS_SOURCE_DIR (README)"
    version=$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null) ||
      die "liblammps-dev is not installed (scripts/install-deps.sh installs it)"
    suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
    [ -n "$suite" ] || die "cannot tell this system's Debian release (VERSION_CODENAME in /etc/os-release)"
    patched=1
    ;;
  4Feb2025)
    version=20250204+dfsg.1-2
    suite=trixie
    patched=0    # Debian's .dsc for this version may be gone from the archive (404)
    ;;
  *) die "usage: $0 installed|4Feb2025" ;;
esac

dest="$(bedload_cache)/lammps-src/$version"
if [ -f "$dest/src/version.h" ]; then
  echo "$dest"
  exit 0
fi
command -v apt-get >/dev/null || die "no apt-get: fetch the LAMMPS source yourself and pass -DLAMMPS_SOURCE_DIR (README)"

work="$(bedload_cache)/apt-$suite"
mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/download"
archive_stanza "$suite" >"$work/sources.sources"
apt_opts=(-o "Dir::Etc::SourceList=$work/sources.sources" -o "Dir::Etc::SourceParts=/nonexistent"
  -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -o "Debug::NoLocking=1"
  -o "APT::Sandbox::User=$(id -un)" -qq)
echo "lammps-source: lammps=$version from $(grep '^URIs:' "$work/sources.sources" | cut -d' ' -f2) $suite (about 130 MB)" >&2
apt-get "${apt_opts[@]}" update >&2
upstream=${version%-*}
# a missing .dsc (404) is no failure as long as the upstream tarball came
(cd "$work/download" && apt-get "${apt_opts[@]}" source --download-only "lammps=$version" \
  >"$work/source.log" 2>&1) || true
orig=$(ls "$work/download/lammps_${upstream#*:}.orig.tar."* 2>/dev/null | head -n 1 || true)
[ -n "$orig" ] || { cat "$work/source.log" >&2; die "could not download lammps=$version (orig tarball)"; }

rm -rf "$dest.tmp"
mkdir -p "$dest.tmp"
dsc="$work/download/lammps_${version#*:}.dsc"
if [ $patched -eq 1 ] && [ -f "$dsc" ] && command -v dpkg-source >/dev/null; then
  dpkg-source --no-check -x "$dsc" "$dest.tmp/tree" >/dev/null
  mv "$dest.tmp/tree" "$dest"
else
  tar xf "$orig" -C "$dest.tmp"
  mv "$dest.tmp"/lammps-* "$dest"
fi
rm -rf "$dest.tmp" "$work/download"
[ -f "$dest/src/version.h" ] || die "unpacked $orig but found no src/version.h"
echo "$dest"
