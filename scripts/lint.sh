#!/usr/bin/env bash
# The lint step: static checks of the C++ sources and of the commit subjects. Exits non-zero
# on any finding, after running every check (each check says what it found).
#
#   scripts/lint.sh [BUILD_DIR]     BUILD_DIR: a configured build of this clone with its
#                                   compile_commands.json (default build/, which
#                                   ./bedload.sh build makes; ./bedload.sh lint builds first)
#
#   1. clang-format --dry-run --Werror   src/USER-BEDLOAD, src/loaders, tests/cpp (.clang-format)
#   2. clang-tidy                        every translation unit of those folders in the build's
#                                        compile_commands.json (.clang-tidy: findings are errors)
#   3. cppcheck                          warning, performance, portability, with
#                                        scripts/cppcheck-suppressions.txt (LAMMPS, MPI, Eigen
#                                        and GoogleTest headers are not analysed)
#   4. commit subjects                   at most 72 characters, for every commit after
#                                        16bc7a9 (the newest commit with a longer one: the
#                                        rule starts after it), merges excepted
#
# Debian 12's clang-format/clang-tidy 14 and cppcheck 2.10 (scripts/install-deps.sh --lint
# installs them); LINT_JOBS (default: the number of cores) clang-tidy processes at once.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd -P)    # physical paths, as in compile_commands.json and git
build=$(cd "${1:-$repo/build}" 2>/dev/null && pwd) ||
  { echo "lint: no build folder ${1:-$repo/build}: run ./bedload.sh build (or ./bedload.sh lint)" >&2; exit 2; }
# shellcheck source=scripts/lib.sh
. "$here/lib.sh"
jobs=${LINT_JOBS:-$(build_jobs)}
cd "$repo" || exit 2
export LC_ALL=C.UTF-8    # subject lengths in characters, not bytes

# 16bc7a9 "contact solve: bed projection only for resting grains; solve bench results" (74
# characters) is the newest commit whose subject is longer than 72: the rule holds after it
subjects_start=16bc7a9d747f60f6039f31ac15e37054b22be314
cpp_dirs=(src/USER-BEDLOAD src/loaders tests/cpp)

for tool in clang-format clang-tidy cppcheck; do
  command -v "$tool" >/dev/null ||
    { echo "lint: $tool is missing (scripts/install-deps.sh --lint installs it)" >&2; exit 2; }
done

failed=()
fail() { [[ " ${failed[*]} " == *" $1 "* ]] || failed+=("$1"); }    # each check once
tmp=$(mktemp -d "$build/lint.XXXXXX")    # inside the build: nothing written elsewhere
trap 'rm -rf "$tmp"' EXIT
section() { printf '== lint: %s\n' "$*"; }
# findings of a tool, paths relative to the clone, each once (headers are seen by many units)
report() { sed -e "s|$repo/||g" -e 's/,-warnings-as-errors\]$/]/' | awk '!seen[$0]++'; }

mapfile -t sources < <(find "${cpp_dirs[@]}" -type f \( -name '*.h' -o -name '*.cpp' \) | sort)

section "clang-format ($(clang-format --version | grep -o 'version [0-9.]*')) on ${#sources[@]} files"
if clang-format --dry-run --Werror "${sources[@]}" >"$tmp/format.txt" 2>&1; then
  echo "clean"
else
  grep -E '^[^ ].*: (error|warning):' "$tmp/format.txt" | report
  echo "lint: clang-format: these files are not formatted; fix with: clang-format -i FILE" >&2
  fail clang-format
fi

section "clang-tidy ($(clang-tidy --version | grep -o 'version [0-9.]*')) with $build/compile_commands.json"
if [ ! -f "$build/compile_commands.json" ]; then
  echo "lint: $build has no compile_commands.json: configure it with CMake first" >&2
  fail clang-tidy
else
  # each translation unit of ours once (the style sources are compiled for two targets)
  /usr/bin/python3 - "$build/compile_commands.json" "$repo" "${cpp_dirs[@]}" >"$tmp/units.txt" <<'EOF'
import json, os, sys
database, repo, dirs = sys.argv[1], sys.argv[2], sys.argv[3:]
units = []
for entry in json.load(open(database)):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if any(path.startswith(os.path.join(repo, d) + os.sep) for d in dirs) and path not in units:
        units.append(path)
print("\n".join(units))
EOF
  # a source file the build does not compile is not linted: say so (reconfigure, or a typo)
  stale=0
  for f in "${sources[@]}"; do
    case "$f" in *.cpp) grep -qxF "$repo/$f" "$tmp/units.txt" ||
      { echo "lint: $f is not compiled by the build in $build (configure it again; a build without GoogleTest or the installed liblammps leaves files out)" >&2; stale=1; } ;;
    esac
  done
  [ "$stale" -eq 0 ] || fail clang-tidy
  if [ ! -s "$tmp/units.txt" ]; then
    echo "lint: no translation unit of ${cpp_dirs[*]} in $build/compile_commands.json (another clone's build?)" >&2
    fail clang-tidy
  else
    echo "$(wc -l <"$tmp/units.txt") translation units, $jobs at a time"
    # one output file per unit; a unit's status is non-zero on any finding (WarningsAsErrors)
    # and on a compiler error. The static analyser runs on the package's own units, where it
    # follows the styles into the kernels; in the unit tests it would spend three quarters
    # of the step's time inside GoogleTest's macros.
    # shellcheck disable=SC2016    # $1..$3 are the child shell's
    tr '\n' '\0' <"$tmp/units.txt" | xargs -0 -P "$jobs" -I{} sh -c \
      'out="$1/tidy.$(echo "$3" | tr / _)"; checks=
       case "$3" in "$4"/tests/cpp/*) checks=--checks=-clang-analyzer-* ;; esac
       clang-tidy -p "$2" --quiet $checks "$3" >"$out.txt" 2>&1 || echo "$3" >"$out.failed"' \
      sh "$tmp" "$build" {} "$repo"
    location='^[^ ].*:[0-9]+:[0-9]+: (warning|error):'
    cat "$tmp"/tidy.*.txt | grep -E "$location" | report >"$tmp/tidy.txt"
    cat "$tmp/tidy.txt"
    for f in "$tmp"/tidy.*.failed; do    # a unit that failed without a finding: its output
      [ -e "$f" ] || continue
      fail clang-tidy
      grep -qE "$location" "${f%.failed}.txt" ||
        { echo "lint: clang-tidy failed on $(sed "s|$repo/||" "$f"):" >&2; tail -20 "${f%.failed}.txt" >&2; }
    done
    if [ -s "$tmp/tidy.txt" ]; then
      echo "lint: clang-tidy: $(wc -l <"$tmp/tidy.txt") finding(s) (checks and the reasons for those left out: .clang-tidy)" >&2
      fail clang-tidy
    fi
    [[ " ${failed[*]} " == *" clang-tidy "* ]] || echo "clean"
  fi
fi

section "cppcheck ($(cppcheck --version)) with scripts/cppcheck-suppressions.txt"
# Only our own headers are on the include path: LAMMPS, MPI, Eigen and GoogleTest are
# third-party (googletest.cfg tells cppcheck the TEST macros). One configuration: the
# LAMMPS version lmp_bedload is built for, as C++17 like the build.
cppcheck_sources=()
for f in "${sources[@]}"; do [[ $f == *.cpp ]] && cppcheck_sources+=("$f"); done
if cppcheck --std=c++17 --language=c++ --enable=warning,performance,portability \
  --error-exitcode=1 --inline-suppr --quiet -j "$jobs" --library=googletest \
  --suppressions-list="$here/cppcheck-suppressions.txt" \
  -DBEDLOAD_LAMMPS_VERSION=20210929 -DLAMMPS_SMALLBIG -Isrc/USER-BEDLOAD -Isrc/loaders \
  --template='{file}:{line}:{column}: {severity}: {message} [{id}]' \
  "${cppcheck_sources[@]}" >"$tmp/cppcheck.txt" 2>&1; then
  echo "clean"
else
  report <"$tmp/cppcheck.txt"
  echo "lint: cppcheck: findings above (justified suppressions only: scripts/cppcheck-suppressions.txt)" >&2
  fail cppcheck
fi

section "commit subjects of at most 72 characters since ${subjects_start:0:7}"
if [ "$(git rev-parse --show-toplevel 2>/dev/null)" != "$repo" ]; then
  echo "not a git clone (an exported tree): skipped"
else
  range=$subjects_start..HEAD
  if ! git cat-file -e "$subjects_start^{commit}" 2>/dev/null; then
    if [ "$(git rev-parse --is-shallow-repository)" = true ]; then
      range=HEAD    # a shallow clone that ends after the start: every commit it has
      echo "(shallow clone without ${subjects_start:0:7}: checking the $(git rev-list --count HEAD) commit(s) it has)"
    else
      echo "lint: commit ${subjects_start:0:7} is not in this clone's history" >&2
      fail subjects
      range=""
    fi
  elif ! git merge-base --is-ancestor "$subjects_start" HEAD; then
    echo "lint: HEAD does not descend from ${subjects_start:0:7}: rebase on main" >&2
    fail subjects
    range=""
  fi
  if [ -n "$range" ]; then
    long=0 count=0
    while IFS= read -r line; do
      subject=${line#* }
      count=$((count + 1))
      if [ ${#subject} -gt 72 ]; then
        echo "${line%% *}: subject of ${#subject} characters: $subject"
        long=$((long + 1))
      fi
    done < <(git log --no-merges --format='%h %s' "$range")
    if [ "$long" -gt 0 ]; then
      echo "lint: $long of $count commit subject(s) longer than 72 characters: one line of at most 72, the detail in the body (git commit --amend, or git rebase -i)" >&2
      fail subjects
    else
      echo "clean ($count commits)"
    fi
  fi
fi

if [ ${#failed[@]} -gt 0 ]; then
  echo "lint: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "lint: all checks clean"
