# Shared by the scripts in scripts/ (sourced, not run).

die() {
  echo "$(basename "$0"): $*" >&2
  exit 1
}

# the BEDLOAD cache, outside the clone: LAMMPS sources and builds, keyed by version and flags
bedload_cache() {
  local cache=${BEDLOAD_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/bedload}
  mkdir -p "$cache"
  (cd "$cache" && pwd)
}

# The deb822 stanza of a deb-src entry for suite $1 on this system's own Debian archive: the
# URI and key of the first configured `deb` entry for the installed release's main archive
# (deb822 *.sources or one-line *.list files), so no host is written in any script.
archive_stanza() {
  local suite=$1 release uri="" key=""
  release=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
  local files=()
  # BEDLOAD_APT_SOURCES: other files to read instead (for tests)
  for f in ${BEDLOAD_APT_SOURCES:-/etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources}; do
    [ -f "$f" ] && files+=("$f")
  done
  [ ${#files[@]} -gt 0 ] || die "no apt sources configured (/etc/apt/sources.list*)"
  read -r uri key < <(awk -v release="$release" '
    function flush() {
      if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " release " ") && comps ~ /main/ && uris != "" && found == "") {
        split(uris, u, " "); found = u[1] " " (signed == "" ? "-" : signed)
      }
      types = suites = comps = uris = signed = ""
    }
    FNR == 1 { flush() }
    FILENAME ~ /\.sources$/ {
      if ($0 ~ /^[ \t]*$/) { flush(); next }
      if ($0 ~ /^[ \t]*#/) next
      key = tolower($1); sub(/:$/, "", key); $1 = ""; sub(/^ +/, "")
      if (key == "types") types = $0
      else if (key == "uris") uris = $0
      else if (key == "suites") suites = $0
      else if (key == "components") comps = $0
      else if (key == "signed-by") signed = $0
      next
    }
    /^[ \t]*deb[ \t]/ && found == "" {
      line = $0; signed = ""
      if (match(line, /\[[^]]*\]/)) {
        options = substr(line, RSTART + 1, RLENGTH - 2)
        line = substr(line, 1, RSTART - 1) substr(line, RSTART + RLENGTH)
        if (match(options, /signed-by=[^ ]+/)) signed = substr(options, RSTART + 10, RLENGTH - 10)
      }
      n = split(line, w, /[ \t]+/)
      if (n >= 4 && w[3] == release) { comps = ""; for (k = 4; k <= n; k++) comps = comps " " w[k]
        if (comps ~ /main/) found = w[2] " " (signed == "" ? "-" : signed) }
    }
    END { flush(); print found }' "${files[@]}")
  [ -n "$uri" ] || die "no 'deb' entry for Debian $release main in this system's apt sources"
  echo "Types: deb-src"
  echo "URIs: $uri"
  echo "Suites: $suite"
  echo "Components: main"
  if [ "$key" != "-" ]; then
    echo "Signed-By: $key"
  elif [ -f /usr/share/keyrings/debian-archive-keyring.gpg ]; then
    echo "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg"
  fi
}

# the number of build jobs: every core the machine has. nproc honours OMP_NUM_THREADS,
# which bedload.sh sets to 1 for LAMMPS runs, so it is asked without it (BEDLOAD_JOBS overrides)
build_jobs() {
  echo "${BEDLOAD_JOBS:-$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)}"
}
