"""Fixtures for the BEDLOAD pytest suite: real LAMMPS instances with the real styles.

In-process tests use Debian's python3-lammps with the styles registered by bedload.lammps();
tests that need MPI ranks, error exits or the plugin run scripts through bedload.runner.
Every scene is built by tests/python/scenes.py.
"""

import os

import numpy as np
import pytest

# libbedload.so loaded first, before any LAMMPS instance (the clear hook); python/ is on
# pytest.ini's pythonpath
import bedload
from bedload import paths, runner
from scenes import D, G, NU, RHO, SIGMA_REL, DragScene  # noqa: F401 (the constants: also here)

REPO = paths.root()    # the source tree: BEDLOAD_ROOT, else this clone
try:
    bedload.load_library()
except OSError:    # not built: the tests that need it say so
    pass


def thermo_table(out):
    """(column names, rows) of the thermo output blocks in a LAMMPS screen output (the
    lines between a "Step ..." header and "Loop time"; warnings skipped)."""
    rows, header, on = [], None, False
    for line in out.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header, on = words, True
            continue
        if on and line.startswith("Loop"):
            on = False
        if on and words and not line.startswith("WARNING"):
            rows.append([float(v) for v in words])
    return header, np.array(rows)


# what a crash (not a LAMMPS error) leaves in the output of a run
CRASH_MARKERS = ("terminate called", "Segmentation", "bad_alloc", "Aborted", "SIGABRT",
                 "SIGSEGV", "Signal: ", "core dumped")


def assert_clear_lammps_error(proc, fragment):
    """The run stopped on a LAMMPS ERROR holding `fragment`, with LAMMPS's error exit
    status 1 and no crash; returns the ERROR line."""
    output = proc.stdout + proc.stderr
    for crash in CRASH_MARKERS:
        assert crash not in output, output[-3000:]
    assert proc.returncode == 1, (proc.returncode, output[-3000:])
    error = runner.lammps_error(output)
    assert error is not None and fragment in error, (error, output[-3000:])
    return error


def edit_lines(base, changes):
    """`base` with each (line prefix, new text) applied: the one line that starts with the
    prefix is replaced by the new text (several lines, or none to delete it)."""
    lines = base.splitlines()
    for prefix, new in changes:
        hits = [i for i, line in enumerate(lines) if line.startswith(prefix)]
        assert len(hits) == 1, f"prefix {prefix!r} matches {len(hits)} lines"
        lines[hits[0]:hits[0] + 1] = new.splitlines()
    return "\n".join(lines) + "\n"


def expect_lammps_error(which, script, fragment):
    """Run `script` with runner `which`; it must stop with an ERROR line holding `fragment`."""
    proc = runner.run(which, script, check=False, timeout=60)
    error = runner.lammps_error(proc.stdout + proc.stderr)
    assert proc.returncode != 0 and error is not None and fragment in error, proc.stdout[-2000:]
    return error


def closing_factory(cls):
    """A pytest fixture body: yields cls(...) makers and closes what they made."""
    made = []

    def make(*args, **kwargs):
        obj = cls(*args, **kwargs)
        made.append(obj)
        return obj

    yield make
    for obj in made:
        obj.close()


@pytest.fixture
def scene():
    """Factory: scene(fix_args, grains, ...) -> scenes.DragScene; closed after the test."""
    yield from closing_factory(DragScene)


def runners_available():
    return [r for r in runner.RUNNERS if runner.available(r)]


@pytest.fixture(params=runner.RUNNERS)
def lammps_runner(request):
    """Each way of running a script from a shell: lmp_bedload, plugin load, in-tree build."""
    if not runner.available(request.param):
        if os.environ.get("BEDLOAD_REQUIRE_ALL_BUILDS") == "1" or request.param == "lmp_bedload":
            pytest.fail(f"runner {request.param} is not built")
        pytest.skip(f"runner {request.param} is not built")
    return request.param


# -- test tiers (pytest.ini's markers; CONTRIBUTING.md, "Running the tests") ----------------

OTHER_LAMMPS_RUNNERS = ("plugin", "intree")    # what the LAMMPS 4Feb2025 pass runs again


def pytest_collection_modifyitems(config, items):
    """Markers that follow from a test's parameters, so that no parametrisation can forget
    them: mpi for nprocs/ranks above 1, lammps2025 for the plugin and in-tree runners; then
    fast for every test that is none of slow, mpi, validation."""
    for item in items:
        params = item.callspec.params if hasattr(item, "callspec") else {}
        ranks = [v for k, v in params.items() if k in ("nprocs", "ranks") and
                 isinstance(v, int)]
        if any(r > 1 for r in ranks):
            item.add_marker(pytest.mark.mpi)
        if any(params.get(k) in OTHER_LAMMPS_RUNNERS for k in ("lammps_runner", "other")):
            item.add_marker(pytest.mark.lammps2025)
        if not any(item.get_closest_marker(m) for m in ("slow", "mpi", "validation")):
            item.add_marker(pytest.mark.fast)


def example_copy(tmp_path, folder, script):
    """examples/<folder>/<script> copied under tmp_path with the clone's potentials/ beside
    it (a link), so that the example runs as shipped (its ../../potentials) and writes its
    outputs there, not into the clone. Returns the copy's path."""
    import shutil
    if not (tmp_path / "potentials").exists():
        (tmp_path / "potentials").symlink_to(REPO / "potentials")
    work = tmp_path / "examples" / folder
    if not work.exists():
        shutil.copytree(REPO / "examples" / folder, work,
                        ignore=shutil.ignore_patterns("log.*", "*.dump", "*.events",
                                                      ".plugin.*", "collisions.txt"))
    return work / script
