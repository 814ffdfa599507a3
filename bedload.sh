#!/usr/bin/env bash
# BEDLOAD set-up and entry points, for a fresh Debian 12 machine. Every command is
# idempotent: it installs the Debian packages it needs (root only for apt-get), fetches
# Debian's LAMMPS source, configures and builds with CMake, then runs.
#
#   ./bedload.sh run     the main job: the five Table 1 runs, single and multi, to convergence,
#                        with the report (results/report.md); --quick for a one-minute version,
#                        other options: ./bedload.sh run --help
#   ./bedload.sh test    the whole test suite: C++ unit tests (CTest) and pytest, through
#                        lmp_bedload, `plugin load` (builds LAMMPS with PLUGIN) and an
#                        in-tree LAMMPS build
#   ./bedload.sh build   dependencies and build only
set -euo pipefail
repo=$(cd "$(dirname "$0")" && pwd)
build="$repo/build"
python=/usr/bin/python3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1

build_package() {
  "$repo/scripts/install-deps.sh" >/dev/null
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
  cmake --build "$build" -j "$(nproc)" >"$build.build.log" 2>&1 ||
    { tail -60 "$build.build.log"; exit 1; }
}

run_main_job() {
  build_package
  echo "== BEDLOAD main job: Table 1 runs 1-5, single and multi (python/bedload/pipeline.py)"
  cd "$repo"
  PYTHONPATH="$repo/python" "$python" -m bedload.pipeline "$@"
}

run_tests() {
  build_package
  echo "== building LAMMPS with the PLUGIN package (first time: about 4 minutes)"
  "$repo/scripts/build-lammps-plugin.sh" >/dev/null
  echo "== building LAMMPS with the BEDLOAD styles in-tree (first time: about 4 minutes)"
  "$repo/scripts/build-lammps-intree.sh" >/dev/null
  echo "== C++ unit tests (CTest)"
  (cd "$build" && ctest --output-on-failure)
  echo "== pytest (Debian's python3-pytest): lmp_bedload, plugin load, in-tree"
  cd "$repo"
  set +e
  BEDLOAD_REQUIRE_ALL_BUILDS=1 "$python" -m pytest "$@"
  status=$?
  set -e
  if [ $status -eq 5 ]; then
    echo "pytest collected no tests" >&2
    exit 1
  fi
  exit $status
}

case "${1:-}" in
  run) shift; run_main_job "$@" ;;
  test) shift; run_tests "$@" ;;
  build) build_package; echo "built: $build/lmp_bedload $build/libbedload.so $build/bedloadplugin.so" ;;
  *) echo "usage: $0 run [--quick] [pipeline options] | test [pytest args] | build" >&2; exit 2 ;;
esac
