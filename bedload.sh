#!/usr/bin/env bash
# BEDLOAD set-up and entry points, for a fresh Debian 12 machine. Every command is
# idempotent: it installs the Debian packages it needs (root only for apt-get), fetches
# Debian's LAMMPS source, configures and builds with CMake, then runs.
#
#   ./bedload.sh run     the main job: the five Table 1 runs, single and multi, to convergence,
#                        with the report (results/report.md); --quick for a one-minute version,
#                        other options: ./bedload.sh run --help
#   ./bedload.sh test    the standard suite (what CI runs): C++ unit tests (CTest) and every
#                        pytest test but `validation`, through lmp_bedload, `plugin load`
#                        (builds LAMMPS with PLUGIN) and an in-tree LAMMPS build; then the
#                        tests marked lammps2025 (plugin and in-tree runners) and the quick
#                        main job again on LAMMPS 4Feb2025 (LAMMPS builds are cached outside
#                        the clone: scripts/build-lammps.sh)
#   ./bedload.sh test-fast   CTest and the pytest tests marked fast, LAMMPS 29Sep2021 through
#                        lmp_bedload only: a few minutes, for every edit
#   ./bedload.sh validate    the long physics validations (pytest -m validation)
#   ./bedload.sh build   dependencies and build only
#   ./bedload.sh lint    the lint step (scripts/lint.sh: clang-format, clang-tidy, cppcheck,
#                        commit subjects) on the build in build/, built first if needed
set -euo pipefail
repo=$(cd "$(dirname "$0")" && pwd)
build="$repo/build"
python=/usr/bin/python3
# shellcheck source=scripts/lib.sh
. "$repo/scripts/lib.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1

build_package() {    # $1: --lint for the lint step's tools too
  local lammps_source
  lammps_source=$("$repo/scripts/install-deps.sh" "$@")
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$lammps_source" \
    >"$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
  cmake --build "$build" -j "$(build_jobs)" >"$build.build.log" 2>&1 ||
    { tail -60 "$build.build.log"; exit 1; }
}

# bedloadplugin.so against another LAMMPS's headers, in build-<label>/ (e.g. 4Feb2025)
build_plugin_for() {
  local label=$1 lammps_source
  lammps_source=$("$repo/scripts/lammps-source.sh" "$label")
  cmake -S "$repo" -B "$build-$label" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$lammps_source" \
    -DBEDLOAD_WITH_INSTALLED_LAMMPS=OFF -DBEDLOAD_WITH_TESTS=OFF >"$build-$label.configure.log" 2>&1 ||
    { cat "$build-$label.configure.log"; exit 1; }
  cmake --build "$build-$label" -j "$(build_jobs)" >"$build-$label.build.log" 2>&1 ||
    { tail -60 "$build-$label.build.log"; exit 1; }
}

# pytest-xdist workers: one more than the cores, as the suite mostly waits for LAMMPS to
# start and stop; the tests of one file share a worker (their module fixtures run once)
test_workers() {    # printf, not echo: echo would take -n as its own option
  printf '%s ' -n "${BEDLOAD_TEST_JOBS:-$(($(build_jobs) + 1))}" --dist loadfile
}

pytest_status() {    # pytest's exit status, where collecting nothing is a failure
  local status=$1
  if [ "$status" -eq 5 ]; then
    echo "pytest collected no tests" >&2
    return 1
  fi
  return "$status"
}

run_main_job() {
  local arg
  for arg in "$@"; do    # --help answers at once: nothing to install or build for it
    if [ "$arg" = --help ] || [ "$arg" = -h ]; then
      PYTHONPATH="$repo/python" exec "$python" -m bedload run "$@"
    fi
  done
  build_package
  echo "== BEDLOAD main job: Table 1 runs 1-5, single and multi (python/bedload/pipeline.py)"
  cd "$repo"
  PYTHONPATH="$repo/python" "$python" -m bedload run "$@"
}

run_tests() {
  build_package
  echo "== LAMMPS $(lammps_label installed) with the PLUGIN package, and with the BEDLOAD styles in-tree (cached; first time about 4 minutes each)"
  BEDLOAD_PLUGIN_LMP=$("$repo/scripts/build-lammps.sh" plugin installed)
  BEDLOAD_INTREE_LMP=$("$repo/scripts/build-lammps.sh" intree installed)
  export BEDLOAD_PLUGIN_LMP BEDLOAD_INTREE_LMP
  echo "== C++ unit tests (CTest)"
  (cd "$build" && ctest --output-on-failure -j "$(build_jobs)")
  echo "== pytest (Debian's python3-pytest): lmp_bedload, plugin load, in-tree"
  cd "$repo"
  local status=0
  # shellcheck disable=SC2046
  BEDLOAD_REQUIRE_ALL_BUILDS=1 "$python" -m pytest $(test_workers) -m "not validation" "$@" ||
    status=$?
  pytest_status $status || exit 1

  # the same suite's plugin and in-tree runners, and the quick main job, on LAMMPS 4Feb2025
  echo "== LAMMPS 4Feb2025 (Debian 13's source) with PLUGIN, and in-tree (cached; first time about 5 minutes each)"
  build_plugin_for 4Feb2025
  BEDLOAD_PLUGIN_LMP=$("$repo/scripts/build-lammps.sh" plugin 4Feb2025)
  BEDLOAD_INTREE_LMP=$("$repo/scripts/build-lammps.sh" intree 4Feb2025)
  BEDLOAD_PLUGIN="$build-4Feb2025/bedloadplugin.so"
  export BEDLOAD_PLUGIN BEDLOAD_PLUGIN_LMP BEDLOAD_INTREE_LMP
  echo "== pytest on LAMMPS 4Feb2025: the tests marked lammps2025 (plugin and in-tree runners)"
  status=0
  # shellcheck disable=SC2046
  BEDLOAD_REQUIRE_ALL_BUILDS=1 "$python" -m pytest $(test_workers) \
    -m "lammps2025 and not validation" "$@" || status=$?
  pytest_status $status || exit 1
  echo "== the quick main job on LAMMPS 4Feb2025 (plugin load)"
  local out
  out=$(mktemp -d)
  PYTHONPATH="$repo/python" "$python" -m bedload run --quick --runner plugin --out "$out" || exit 1
  grep -q "LAMMPS (4 Feb 2025" "$out/report.md" ||
    { echo "the quick main job's report does not name LAMMPS 4 Feb 2025" >&2; exit 1; }
  rm -rf "$out"
}

run_fast_tests() {    # CTest and pytest -m fast, lmp_bedload only: no LAMMPS build
  build_package
  echo "== C++ unit tests (CTest)"
  (cd "$build" && ctest --output-on-failure -j "$(build_jobs)")
  echo "== pytest -m fast (lmp_bedload and in-process LAMMPS; other runners skipped)"
  cd "$repo"
  local status=0
  # shellcheck disable=SC2046
  "$python" -m pytest $(test_workers) -m "fast and not lammps2025" "$@" || status=$?
  pytest_status $status || exit 1
}

run_validations() {    # the long physics validations, on lmp_bedload
  build_package
  echo "== pytest -m validation (the long physics validations)"
  cd "$repo"
  local status=0
  # shellcheck disable=SC2046
  "$python" -m pytest $(test_workers) -m validation "$@" || status=$?
  if [ "$status" -eq 5 ]; then
    echo "no test is marked validation yet"
    return 0
  fi
  return "$status"
}

lammps_label() {    # the installed liblammps's version, for messages
  dpkg-query -W -f='${Version}' liblammps-dev 2>/dev/null || echo "(installed)"
}

case "${1:-}" in
  run) shift; run_main_job "$@" ;;
  test) shift; run_tests "$@" ;;
  test-fast) shift; run_fast_tests "$@" ;;
  validate) shift; run_validations "$@" ;;
  build) build_package; echo "built: $build/lmp_bedload $build/libbedload.so $build/bedloadplugin.so" ;;
  lint) build_package --lint; exec "$repo/scripts/lint.sh" "$build" ;;
  *) echo "usage: $0 run [--quick] [pipeline options] | test [pytest args] | test-fast [pytest args] | validate [pytest args] | build | lint" >&2; exit 2 ;;
esac
