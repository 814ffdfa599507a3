"""python/bedload as a package (issue 12): the `bedload` command, one version, files found
through bedload.paths from explicit settings, and the versions in the report."""

import os
import re
import shutil
import subprocess
import sys
import tomllib
from dataclasses import replace
from importlib import resources
from pathlib import Path

import pytest

import bedload
from bedload import paths, pipeline, report, runner

REPO = paths.root()
PACKAGE = Path(str(resources.files("bedload")))
LOG_START = "LAMMPS (29 Sep 2021 - Update 2)\n  using 1 OpenMP thread(s) per MPI task\n"


def bedload_command(*args, env=None, pythonpath=PACKAGE.parent):
    """`python3 -m bedload ARGS` in a fresh interpreter, from a folder outside the clone."""
    env = dict(os.environ if env is None else env, PYTHONPATH=str(pythonpath))
    return subprocess.run([sys.executable, "-m", "bedload", *args], capture_output=True,
                          text=True, env=env, cwd=Path("/"), timeout=60,
                          stdin=subprocess.DEVNULL)


def test_help_lists_the_subcommands():
    proc = bedload_command("--help")
    assert proc.returncode == 0, proc.stderr
    for command in ("run", "report", "paths"):
        assert re.search(rf"^\s+{command}\s", proc.stdout, re.M), (command, proc.stdout)


def test_run_help_lists_the_main_job_options():
    proc = bedload_command("run", "--help")
    assert proc.returncode == 0, proc.stderr
    for option in ("--quick", "--runs", "--out", "--runner", "--root", "--build"):
        assert option in proc.stdout, option


def test_version_is_cmake_project_version():
    cmake = (REPO / "CMakeLists.txt").read_text()
    version = re.search(r"project\s*\(\s*BEDLOAD\s+VERSION\s+([0-9.]+)", cmake).group(1)
    assert bedload.__version__ == version
    proc = bedload_command("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"BEDLOAD {version}", proc.stdout


def test_pyproject_takes_the_version_and_the_command_from_the_package():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    assert "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "bedload.__version__"}
    assert project["project"]["scripts"]["bedload"] == "bedload.cli:main"
    assert project["tool"]["setuptools"]["package-dir"] == {"": "python"}


def test_report_preamble_names_bedload_git_and_lammps_versions(tmp_path):
    log = tmp_path / "log.lammps"
    log.write_text(LOG_START)
    text = "\n".join(report.preamble(pipeline.QUICK, log, commit="abc1234-dirty"))
    assert f"BEDLOAD {bedload.__version__} (git abc1234-dirty)" in text
    assert "on LAMMPS (29 Sep 2021 - Update 2)" in text    # as the log's first line
    assert report.lammps_version(log) == "29 Sep 2021 - Update 2"


def test_report_versions_unknown_without_log_or_git(tmp_path):
    (tmp_path / "log.lammps").write_text("not a LAMMPS log\n")
    assert report.lammps_version(tmp_path / "log.lammps") is None
    assert report.lammps_version(tmp_path / "missing.log") is None
    assert report.git_commit(tmp_path) == "unknown"
    assert "LAMMPS (version unknown)" in "\n".join(report.preamble(pipeline.QUICK, None, commit="x"))


def test_first_log_is_found_in_a_main_job_folder(tmp_path):
    folder = pipeline.stage_dir(tmp_path, 3, "single")
    folder.mkdir(parents=True)
    (folder / "log.lammps").write_text(LOG_START)
    assert report.first_log(tmp_path, (1, 3)) == folder / "log.lammps"
    assert report.first_log(tmp_path, (1,)) is None


def test_settings_file_round_trip(tmp_path):
    settings = replace(pipeline.QUICK, runs=(3,), runner="plugin", tolerance=0.005)
    pipeline.write_settings(tmp_path, settings)
    assert pipeline.read_settings(tmp_path) == settings
    with pytest.raises(paths.PathError, match="no main job ran there"):
        pipeline.read_settings(tmp_path / "nothing")


def test_no_sys_path_edits():
    edits = ("sys.path." + "insert", "sys.path." + "append")
    found = [f"{path.relative_to(REPO)}: {edit}"
             for folder in ("python", "tests", "bench", "examples")
             for path in sorted((REPO / folder).rglob("*.py"))
             for edit in edits if edit in path.read_text(errors="replace")]
    assert not found


def test_default_locations_are_the_clone():
    assert (REPO / "potentials" / "bedload_reference.cgs").is_file()
    assert paths.main_script() == REPO / "examples" / "bedload" / "in.bedload"
    assert paths.build() == REPO / "build" or "BEDLOAD_BUILD" in os.environ
    assert runner.REPO == REPO


def test_bad_root_setting_names_it(tmp_path, monkeypatch):
    monkeypatch.setenv("BEDLOAD_ROOT", str(tmp_path))
    with pytest.raises(paths.PathError, match=r"BEDLOAD_ROOT=.*not a BEDLOAD source tree"):
        paths.root()
    with pytest.raises(paths.PathError, match="BEDLOAD_ROOT"):
        paths.main_script()


def test_bad_build_settings_name_them(tmp_path, monkeypatch):
    monkeypatch.delenv("BEDLOAD_LMP", raising=False)
    monkeypatch.setenv("BEDLOAD_BUILD", str(tmp_path))
    with pytest.raises(paths.PathError, match=r"not found at .*BEDLOAD_LMP.*BEDLOAD_BUILD"):
        paths.require("lmp_bedload")
    assert not runner.available("lmp_bedload")
    monkeypatch.setenv("BEDLOAD_LMP", str(tmp_path / "lmp_missing"))
    with pytest.raises(paths.PathError, match=r"BEDLOAD_LMP=.*lmp_missing is not a file"):
        runner.require("lmp_bedload")
    with pytest.raises(ValueError, match="unknown built file"):
        paths.built("lmp")


def test_run_stops_with_the_setting_when_the_runner_is_missing(tmp_path):
    env = dict(os.environ, BEDLOAD_LMP=str(tmp_path / "lmp_missing"))
    proc = bedload_command("run", "--quick", "--out", str(tmp_path / "out"), env=env)
    assert proc.returncode == 1
    assert "BEDLOAD_LMP=" in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


def test_package_outside_a_clone_needs_bedload_root(tmp_path):
    """An installed copy (not inside a clone) finds nothing by itself and says which
    setting to give; with BEDLOAD_ROOT it finds the source tree."""
    shutil.copytree(PACKAGE, tmp_path / "site" / "bedload",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if not k.startswith("BEDLOAD_")}
    proc = bedload_command("paths", env=env, pythonpath=tmp_path / "site")
    assert proc.returncode == 1 and "set BEDLOAD_ROOT" in proc.stdout, proc.stdout
    proc = bedload_command("paths", env=dict(env, BEDLOAD_ROOT=str(REPO)),
                           pythonpath=tmp_path / "site")
    assert re.search(rf"^root\s+{re.escape(str(REPO))}\s+\(BEDLOAD_ROOT\)", proc.stdout, re.M), \
        proc.stdout
