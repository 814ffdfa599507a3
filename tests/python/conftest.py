"""Fixtures for the BEDLOAD pytest suite: real LAMMPS instances with the real styles.

In-process tests use Debian's python3-lammps with the styles registered by bedload.lammps();
tests that need MPI ranks, error exits or the plugin run scripts through bedload.runner.
"""

import os

import numpy as np
import pytest

import bedload  # (must come before lammps: the clear hook); python/ is on pytest.ini's pythonpath
from bedload import paths, runner

REPO = paths.root()    # the source tree: BEDLOAD_ROOT, else this clone

# reference material, CGS (doc/model.md, section 5)
D = 0.5            # grain diameter (cm)
SIGMA_REL = 2.60   # sigma / rho
RHO = 1.0          # g/cm^3
NU = 0.01          # cm^2/s
G = 980.0          # cm/s^2


def sorted_by_id(lmp, values):
    """Rows of a per-atom array in atom id order (single rank)."""
    n = lmp.get_natoms()
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")[:n]))
    return np.array(values[:n])[order]


def positions_velocities(lmp):
    """(x, v) as (n, 3) arrays sorted by atom id."""
    return (sorted_by_id(lmp, lmp.numpy.extract_atom("x")),
            sorted_by_id(lmp, lmp.numpy.extract_atom("v")))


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


class LammpsScene:
    """What every in-process test scene does: run steps, read the grains, close."""

    lmp = None

    def run(self, steps):
        self.lmp.command(f"run {steps} pre no post no")
        return self

    def state(self):
        """(x, v) as (n, 3) arrays sorted by atom id."""
        return positions_velocities(self.lmp)

    def close(self):
        self.lmp.close()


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


class Scene(LammpsScene):
    """A LAMMPS instance holding grains in a periodic box, driven by fix bedload/drag."""

    def __init__(self, fix_args, grains, diameter=D, sigma_rel=SIGMA_REL, dt=1e-3,
                 dimension=2, box=(0.0, 50.0, 0.0, 400.0), before="", extra=""):
        self.lmp = bedload.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        zlo, zhi = (-0.5 * diameter, 0.5 * diameter) if dimension == 2 else (0.0, box[1])
        commands = [
            "units cgs", f"dimension {dimension}", "boundary p p p", "atom_style sphere",
            "neigh_modify delay 0 every 1 check yes",
            "atom_modify map array",
            f"region box block {box[0]} {box[1]} {box[2]} {box[3]} {zlo} {zhi}",
            "create_box 1 box",
        ]
        for g in grains:
            x, y = g[0], g[1]
            z = 0.0 if dimension == 2 else 0.5 * box[1]
            commands.append(f"create_atoms 1 single {x} {y} {z}")
        commands += [
            f"set type 1 diameter {diameter}",
            f"set type 1 density {sigma_rel * RHO}",
        ]
        for i, g in enumerate(grains):
            if len(g) > 2:
                commands.append(f"set atom {i + 1} vx {g[2]} vy {g[3]}")
        commands += [before, f"fix fluid all bedload/drag {fix_args}"]
        if dimension == 2:
            commands.append("fix 2d all enforce2d")
        commands += [f"timestep {dt}", extra, "run 0 post no"]
        self.lmp.commands_string("\n".join(commands))

    def fix_vector(self, index):
        return self.lmp.extract_fix("fluid", 0, 1, index)

    def fix_peratom(self):
        """fix bedload/drag per-atom array (Ux, Uy, Uz, Re), sorted by atom id."""
        return sorted_by_id(self.lmp, self.lmp.numpy.extract_fix("fluid", 1, 2))

    def time(self):
        return self.lmp.get_thermo("time")

@pytest.fixture
def scene():
    """Factory: scene(fix_args, grains, ...) -> Scene; closed after the test."""
    yield from closing_factory(Scene)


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
