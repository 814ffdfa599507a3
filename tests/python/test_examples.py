"""Every example against its reference logs, in LAMMPS's naming: examples/<name>/
log.<LAMMPS date>.<example>.g++.<ranks> (e.g. log.29Sep21.drag.g++.2), for each LAMMPS
version the suite runs (29Sep2021, 4Feb2025). A fresh run's key lines, its thermo rows and
its "BEDLOAD ..." summary lines, must match the reference's.

The reference logs are written by the same test with BEDLOAD_WRITE_REFERENCE_LOGS=1 (for
the LAMMPS of the runner it is given; lmp_bedload for 29Sep2021, the plugin runner for
4Feb2025):

    BEDLOAD_WRITE_REFERENCE_LOGS=1 /usr/bin/python3 -m pytest tests/python/test_examples.py

The examples are deterministic, so on the builds the suite makes the rows are the same to
the digits printed; a different compiler or flags may change the last digits of chaotic
runs (collisions), which the relative tolerance below allows for over their short runs.

The reference logs only catch changes: test_example_physics.py checks the same fresh runs
against physics (closed forms, conservation laws, the collision and rebound laws).
"""

import functools
import os
import re

import numpy as np
import pytest

from bedload import paths, runner
from conftest import example_copy

REPO = paths.root()
# example folder, input, variables for the fresh run (a shorter run compares the rows the
# two have in common)
EXAMPLES = {
    "drag": ("drag", "in.drag", {}),
    "wall": ("wall", "in.wall", {}),
    "compare": ("pair", "in.compare", {}),
    "bedload": ("bedload", "in.bedload", {}),
    # the landing until the first layers have landed, a thermo row every 5 steps (the free
    # fall and the energy of test_example_physics.py)
    "landing3d": ("contacts", "in.landing3d", {"t_end": 0.15, "thermo_every": 5}),
    "friction": ("friction", "in.friction", {}),
    "impact_depth": ("friction", "in.impact_depth", {}),
}
RTOL = 1e-6
MONTHS = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()


def lammps_date(log_text):
    """LAMMPS's short version date from a log's first line: 'LAMMPS (29 Sep 2021 ...' ->
    '29Sep21'."""
    found = re.search(r"LAMMPS \((\d+) (\w{3})\w* (\d{4})", log_text)
    assert found, log_text[:200]
    day, month, year = found.groups()
    assert month in MONTHS, month
    return f"{int(day)}{month}{year[2:]}"


def key_lines(log_text):
    """(thermo blocks, BEDLOAD lines): each block a (header, rows) of the lines between a
    'Step ...' header and 'Loop time'."""
    blocks, summary, header, rows = [], [], None, []
    for line in log_text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header, rows = words, []
            continue
        if header is not None:
            if line.startswith("Loop time"):
                blocks.append((header, np.array(rows)))
                header = None
            elif words and not line.startswith("WARNING"):
                try:
                    rows.append([float(w) for w in words])
                except ValueError:
                    pass    # a line another command printed between the rows
        if line.startswith("BEDLOAD "):
            summary.append(line)
    return blocks, summary


def numbers(line):
    return [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?", line)]


def run_example(tmp_path, which, name, nprocs, variables):
    """(log text, folder) of one run of example `name` with `variables` (-var), in a copy of
    the example folder under tmp_path."""
    folder, script, _ = EXAMPLES[name]
    # a copy of the clone's layout, so that the example runs as shipped (its own relative
    # paths) and writes nothing into the clone
    path = example_copy(tmp_path, folder, script)
    runner.run(which, path, nprocs=nprocs, variables=variables,
               extra_args=("-log", "log.fresh", "-screen", "none"), timeout=1200)
    return (path.parent / "log.fresh").read_text(), path.parent


_RUNS = {}    # (runner, example, ranks, variables) -> (log text, folder), for the session


def shared_run(tmp_path_factory, which, name, nprocs, variables=None):
    """(log text, folder) of the run of example `name` (with the test's variables of EXAMPLES
    unless given), made once per session: the reference-log and the physics tests
    (test_example_physics.py) share it."""
    variables = dict(EXAMPLES[name][2] if variables is None else variables)
    key = (which, name, nprocs, tuple(sorted(variables.items())))
    if key not in _RUNS:
        tmp = tmp_path_factory.mktemp(f"{name}-{which}-{nprocs}")
        _RUNS[key] = run_example(tmp, which, name, nprocs, variables)
    return _RUNS[key]


@pytest.fixture(scope="session")
def example_output(tmp_path_factory):
    """example_output(runner, name, nprocs, variables=None): shared_run's (log, folder)."""
    return functools.partial(shared_run, tmp_path_factory)


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi)])
@pytest.mark.parametrize("name", list(EXAMPLES))
def test_example_matches_its_reference_log(example_output, lammps_runner, name, nprocs):
    write = os.environ.get("BEDLOAD_WRITE_REFERENCE_LOGS") == "1"
    fresh, _ = example_output(lammps_runner, name, nprocs, variables={} if write else None)
    date = lammps_date(fresh)
    folder = REPO / "examples" / EXAMPLES[name][0]
    reference_path = folder / f"log.{date}.{name}.g++.{nprocs}"
    if write:
        reference_path.write_text(fresh)
        return
    assert reference_path.is_file(), (
        f"no reference log {reference_path.name} for LAMMPS {date}: write them with "
        f"BEDLOAD_WRITE_REFERENCE_LOGS=1")
    blocks, summary = key_lines(fresh)
    ref_blocks, ref_summary = key_lines(reference_path.read_text())
    assert blocks and len(blocks) == len(ref_blocks)
    for (header, rows), (ref_header, ref_rows) in zip(blocks, ref_blocks):
        assert header == ref_header
        # the fresh run may be shorter: the rows of the steps both have
        common = [k for k, step in enumerate(rows[:, 0]) if step in set(ref_rows[:, 0])]
        assert len(common) >= min(2, len(rows))
        for k in common:
            ref = ref_rows[list(ref_rows[:, 0]).index(rows[k, 0])]
            np.testing.assert_allclose(rows[k], ref, rtol=RTOL, atol=1e-12,
                                       err_msg=f"{name}, step {rows[k, 0]:.0f}: {header}")
    if not EXAMPLES[name][2]:    # a run as long as the reference: the same summary lines
        assert len(summary) == len(ref_summary) > 0
        for line, ref in zip(summary, ref_summary):
            assert re.sub(r"[-+\d.eE]+", "#", line) == re.sub(r"[-+\d.eE]+", "#", ref)
            np.testing.assert_allclose(numbers(line), numbers(ref), rtol=RTOL, atol=1e-12,
                                       err_msg=line)
