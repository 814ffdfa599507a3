"""The build a user runs: CMake against a LAMMPS source tree without apt or third_party/,
its options and errors, the install rules, and the scripts' reading of apt sources."""

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from bedload import paths, runner

REPO = paths.root()
SCRIPTS = REPO / "scripts"


def cmake_cache(name):
    """A value of the package build's CMakeCache.txt."""
    cache = (paths.build() / "CMakeCache.txt").read_text()
    found = re.search(rf"^{name}:[A-Z]+=(.*)$", cache, re.M)
    assert found, f"{name} not in {paths.build()}/CMakeCache.txt"
    return found.group(1)


def configure(tmp_path, *options):
    return subprocess.run(["cmake", "-S", str(REPO), "-B", str(tmp_path / "build"), *options],
                          capture_output=True, text=True, timeout=300)


@pytest.mark.lammps2025
def test_plugin_only_build_needs_nothing_but_a_lammps_source_tree(tmp_path):
    source = cmake_cache("LAMMPS_SOURCE_DIR")
    proc = configure(tmp_path, f"-DLAMMPS_SOURCE_DIR={source}",
                     "-DBEDLOAD_WITH_INSTALLED_LAMMPS=OFF", "-DLAMMPS_SIZES=bigbig")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "bedloadplugin.so against the headers in" in proc.stdout
    assert "bigbig" in proc.stdout
    commands = (tmp_path / "build" / "compile_commands.json").read_text()
    assert "-DLAMMPS_BIGBIG" in commands and "-DLAMMPS_SMALLBIG" not in commands
    assert "third_party" not in commands


@pytest.mark.parametrize("options, message", [
    (["-DLAMMPS_SOURCE_DIR=/nonexistent"], "is not a LAMMPS source tree"),
    (["-DLAMMPS_SIZES=huge"], "LAMMPS_SIZES is 'huge'; valid: smallbig;bigbig;smallsmall"),
])
def test_bad_build_settings_are_clear_errors(tmp_path, options, message):
    source = cmake_cache("LAMMPS_SOURCE_DIR")
    proc = configure(tmp_path, f"-DLAMMPS_SOURCE_DIR={source}", *options)
    assert proc.returncode != 0
    assert message in re.sub(r"\s+", " ", proc.stderr)


def test_install_rules_give_a_working_tree(tmp_path):
    prefix = tmp_path / "prefix"
    proc = subprocess.run(["cmake", "--install", str(paths.build()), "--prefix", str(prefix)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    libdir = next(p for p in prefix.iterdir() if p.name.startswith("lib"))
    assert (libdir / "bedload" / "bedloadplugin.so").is_file()
    assert (prefix / "share" / "bedload" / "potentials" / "bedload_reference.cgs").is_file()
    assert (prefix / "share" / "bedload" / "examples" / "drag" / "in.drag").is_file()
    assert (prefix / "share" / "doc" / "BEDLOAD" / "fix_bedload_drag.rst").is_file()
    if runner.lmp_bedload_path().is_file():
        # the installed program finds the installed libbedload.so (RPATH), not the build's
        lmp = prefix / "bin" / "lmp_bedload"
        assert (libdir / "libbedload.so").is_file()
        out = subprocess.run([str(lmp), "-h"], capture_output=True, text=True, timeout=60,
                             env=runner.mpi_environment(), stdin=subprocess.DEVNULL)
        assert out.returncode == 0, out.stderr
        assert "Large-scale Atomic/Molecular Massively Parallel Simulator" in out.stdout


def archive_stanza(tmp_path, text, name):
    sources = tmp_path / name
    sources.write_text(text)
    env = dict(os.environ, BEDLOAD_APT_SOURCES=str(sources))
    return subprocess.run(["bash", "-c", f". {SCRIPTS / 'lib.sh'}; archive_stanza trixie"],
                          capture_output=True, text=True, env=env, timeout=30)


RELEASE = subprocess.run(["bash", "-c", ". /etc/os-release; echo $VERSION_CODENAME"],
                         capture_output=True, text=True).stdout.strip()


@pytest.mark.skipif(not RELEASE, reason="not a Debian-like system")
def test_source_entry_takes_the_systems_own_archive(tmp_path):
    # one-line format with options, security and deb-src entries before the main archive
    one_line = (f"# a comment\ndeb-src http://src.example/debian {RELEASE} main\n"
                f"deb http://security.example/debian-security {RELEASE}-security main\n"
                f"deb [arch=amd64 signed-by=/keys/mirror.gpg] http://mirror.example/debian "
                f"{RELEASE} main contrib\n")
    proc = archive_stanza(tmp_path, one_line, "sources.list")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["Types: deb-src", "URIs: http://mirror.example/debian",
                                        "Suites: trixie", "Components: main",
                                        "Signed-By: /keys/mirror.gpg"]
    # deb822, with comments inside the stanza
    deb822 = (f"Types: deb\n# snapshot\nURIs: http://other.example/debian\n"
              f"Suites: {RELEASE} {RELEASE}-updates\nComponents: main\n"
              f"Signed-By: /keys/other.gpg\n")
    proc = archive_stanza(tmp_path, deb822, "debian.sources")
    assert proc.returncode == 0, proc.stderr
    assert "URIs: http://other.example/debian" in proc.stdout
    assert "Signed-By: /keys/other.gpg" in proc.stdout
    # nothing usable: a clear error
    proc = archive_stanza(tmp_path, f"deb http://x.example/ubuntu other main\n", "x.list")
    assert proc.returncode != 0
    assert f"no 'deb' entry for Debian {RELEASE} main" in proc.stderr


def test_lammps_source_rejects_an_unknown_version():
    proc = subprocess.run([str(SCRIPTS / "lammps-source.sh"), "1Jan1999"], capture_output=True,
                          text=True, timeout=30)
    assert proc.returncode != 0 and "usage" in proc.stderr


@pytest.mark.skipif(shutil.which("dpkg-query") is None, reason="not a Debian system")
def test_install_deps_touches_nothing_when_nothing_is_missing(tmp_path):
    # with every package installed and the source cached (the suite's own state), it only
    # prints the source tree, without apt-get: a PATH whose apt-get and sudo fail proves it
    fake = tmp_path / "bin"
    fake.mkdir()
    for tool in ("apt-get", "sudo"):
        (fake / tool).write_text("#!/bin/sh\necho called $0 >&2\nexit 97\n")
        (fake / tool).chmod(0o755)
    env = dict(os.environ, PATH=f"{fake}:{os.environ['PATH']}")
    proc = subprocess.run([str(SCRIPTS / "install-deps.sh")], capture_output=True, text=True,
                          env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "called" not in proc.stderr
    assert Path(proc.stdout.strip(), "src", "version.h").is_file()


def lammps_date(lmp):
    """The version date a LAMMPS executable reports in its -h header, as yyyymmdd."""
    out = subprocess.run([str(lmp), "-h"], capture_output=True, text=True, timeout=60,
                         env=runner.mpi_environment(), stdin=subprocess.DEVNULL).stdout
    found = re.search(r"Simulator - (\d+) (\w{3}) (\d{4})", out)
    assert found, out[:400]
    months = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
    day, month, year = found.groups()
    return int(f"{year}{months.index(month) + 1:02d}{int(day):02d}")


@pytest.mark.lammps2025
def test_plugin_path_loads_the_plugin_at_start(tmp_path):
    """LAMMPS 2022 and later load every *plugin.so of LAMMPS_PLUGIN_PATH's folders at start:
    a script with no `plugin load` line then uses the styles (the README's install path)."""
    if not runner.available("plugin"):
        pytest.fail("runner plugin is not built")
    lmp = runner.plugin_lmp_path()
    if lammps_date(lmp) < 20220101:
        pytest.skip("LAMMPS before 2022 has no LAMMPS_PLUGIN_PATH")
    script = tmp_path / "in.autoload"
    script.write_text("units cgs\natom_style sphere\nregion box block 0 1 0 1 0 1\n"
                      "create_box 1 box\nfix fluid all bedload/drag fluid 1.0 0.01\n"
                      "print \"autoload ok\"\n")
    env = dict(runner.mpi_environment(), LAMMPS_PLUGIN_PATH=str(runner.plugin_path().parent))
    proc = subprocess.run([str(lmp), "-in", str(script), "-log", "none"], capture_output=True,
                          text=True, timeout=120, env=env, cwd=tmp_path, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "autoload ok" in proc.stdout
