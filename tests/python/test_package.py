"""python/bedload as a package (issue 12): the `bedload` command, one version, files found
through bedload.paths from explicit settings, and the versions in the report."""

import ast
import os
import re
import shutil
import subprocess
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from importlib import resources
from pathlib import Path

import pytest

import bedload
from bedload import paths, report, runner
from bedload.job import read_settings
from bedload.layout import JobLayout
from bedload.job import QUICK, write_settings
from bedload.provenance import first_log, git_commit
from bedload.readers import log_version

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
    text = "\n".join(report.preamble(QUICK, log, commit="abc1234-dirty"))
    assert f"BEDLOAD {bedload.__version__} (git abc1234-dirty)" in text
    assert "on LAMMPS (29 Sep 2021 - Update 2)" in text    # as the log's first line
    assert log_version(log) == "29 Sep 2021 - Update 2"


def test_report_versions_unknown_without_log_or_git(tmp_path):
    (tmp_path / "log.lammps").write_text("not a LAMMPS log\n")
    assert log_version(tmp_path / "log.lammps") is None
    assert log_version(tmp_path / "missing.log") is None
    assert git_commit(tmp_path) == "unknown"
    assert "LAMMPS (version unknown)" in "\n".join(report.preamble(QUICK, None, commit="x"))


def test_first_log_is_found_in_a_main_job_folder(tmp_path):
    files = JobLayout(tmp_path).stage(3, "single")
    files.folder.mkdir(parents=True)
    files.log.write_text(LOG_START)
    assert first_log(tmp_path, (1, 3)) == files.log
    assert first_log(tmp_path, (1,)) is None


def test_settings_file_round_trip(tmp_path):
    settings = replace(QUICK, runs=(3,), runner="plugin", tolerance=0.005)
    write_settings(tmp_path, settings)
    assert read_settings(tmp_path) == settings
    with pytest.raises(paths.PathError, match="no main job ran there"):
        read_settings(tmp_path / "nothing")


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


# -- the package's import graph: no module imports one that imports it back ----------------

def package_modules():
    """{module name: file} of the bedload package ("bedload" for its __init__.py)."""
    return {"bedload" if path.stem == "__init__" else f"bedload.{path.stem}": path
            for path in sorted(PACKAGE.glob("*.py"))}


def imported_modules(path, modules):
    """The package modules that the module in `path` imports anywhere in its text (at the
    top or inside a function), by the ast module: `from . import x`, `from .x import y`,
    `import bedload.x`, `from bedload import x`."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name in modules)
        elif isinstance(node, ast.ImportFrom):
            if node.level == 1:
                base = "bedload" + (f".{node.module}" if node.module else "")
            elif node.level == 0 and node.module and node.module.split(".")[0] == "bedload":
                base = node.module
            else:
                continue
            if base == "bedload":    # from . import x: the module x, or a name of __init__
                found.update(f"bedload.{alias.name}" if f"bedload.{alias.name}" in modules
                             else "bedload" for alias in node.names)
            else:
                found.add(base)
    return found


def import_cycle(graph):
    """A list of modules [a, b, ..., a] that import each other around a circle, or None."""
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for other in sorted(graph.get(node, ())):
            if state.get(other) == "open":
                return stack[stack.index(other):] + [other]
            if other not in state:
                cycle = visit(other)
                if cycle:
                    return cycle
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            cycle = visit(node)
            if cycle:
                return cycle
    return None


def test_import_cycle_finds_a_circle():
    assert import_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert import_cycle({"a": {"b"}, "b": {"a"}}) == ["a", "b", "a"]
    assert import_cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


def test_package_modules_import_no_circle():
    """No two modules of the package import each other, directly or around a longer circle
    (imports inside functions count too)."""
    modules = package_modules()
    graph = {name: imported_modules(path, modules) - {name} for name, path in modules.items()}
    # the graph is read: the pipeline and the report share the on-disk layout and the job
    assert {"bedload.layout", "bedload.job"} <= graph["bedload.pipeline"]
    assert {"bedload.layout", "bedload.job"} <= graph["bedload.report"]
    assert import_cycle(graph) is None, " -> ".join(import_cycle(graph))
    assert "bedload.pipeline" not in graph["bedload.report"]
    assert "bedload.report" not in graph["bedload.pipeline"]


def test_every_module_imports_alone_in_a_fresh_interpreter():
    """Each module imported first, by itself, in a new interpreter (an import circle that
    works in one order fails in another); bedload.__main__ runs the command, so it is
    imported as the command itself (--version)."""
    names = [name for name in package_modules() if name != "bedload.__main__"]
    env = dict(os.environ, PYTHONPATH=str(PACKAGE.parent))

    def fresh(name):
        return subprocess.run([sys.executable, "-c", f"import {name}"], capture_output=True,
                              text=True, env=env, cwd=Path("/"), timeout=120,
                              stdin=subprocess.DEVNULL)

    with ThreadPoolExecutor(max_workers=4) as pool:
        results = dict(zip(names, pool.map(fresh, names)))
    failed = {name: proc.stderr[-2000:] for name, proc in results.items() if proc.returncode}
    assert not failed, failed
    assert bedload_command("--version").returncode == 0
