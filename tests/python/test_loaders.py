"""lmp_bedload's command line, where LAMMPS acts inside its constructor: `-h` lists the BEDLOAD
styles among LAMMPS's own, and `-restart2data` (`-r2data`) converts a restart that names them
into a data file that reads back (the post_create and help hooks of bedload_hooks.cpp)."""

import shutil
import subprocess

import pytest

from bedload import runner
from scenes import script

FIXES = ("bedload/collisions", "bedload/converge", "bedload/drag", "bedload/wall")
PAIRS = ("bedload/restitution",)
COEFFS = ("1 1 0.8 0.6", "1 2 0.3 0.4", "2 2 0.5 0.9")    # pair ij lines of the scene

SETUP = dict(boundary="p f p", ghost_velocities=True, setup="pair_style bedload/restitution")
FIXES_SCRIPT = f"""fix fluid all bedload/drag fluid 1.0 0.01 weight 980 0 -1 0
fix bed all bedload/wall regular diameter 0.5 plane 0.0 &
    coeffs {runner.REPO / "potentials" / "bedload_wall.coeffs"} regular
fix coll all bedload/collisions
fix 2d all enforce2d
timestep 1e-4
"""
SCENE = script("pair_coeff 1 1 0.8 0.6", "pair_coeff 2 2 0.5 0.9", "pair_coeff 1 2 0.3 0.4",
               FIXES_SCRIPT, "run 10", "write_restart scene.restart",
               "write_data reference.data pair ij",
               grains=[(2.0, 2.0), (5.0, 3.0, 10.0, 5.0), (8.0, 4.0)], grain_types=[1, 2, 1],
               types=2, box=(0, 20, -0.5, 10), **SETUP)
READ_BACK = script(FIXES_SCRIPT, "run 0 post no", "write_data again.data pair ij", "run 10",
                   data="{data}", **SETUP)


def lmp_bedload(args, cwd, nprocs=1):
    """Run lmp_bedload with the command-line `args` (no input script) in folder `cwd`."""
    if not runner.available("lmp_bedload"):
        pytest.fail("lmp_bedload is not built")
    command = [str(runner.lmp_bedload_path())] + list(args)
    if nprocs > 1:
        command = [shutil.which("mpirun") or "mpirun", "-np", str(nprocs), "--oversubscribe"] \
            + command
    return subprocess.run(command, cwd=cwd, env=runner.mpi_environment(), capture_output=True,
                          text=True, timeout=120, stdin=subprocess.DEVNULL)


def help_section(text, heading):
    """The style names LAMMPS's help lists under `heading` ("* Fix styles" and so on): the
    rows after the heading line, up to the blank line that ends them."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(heading))
    names = []
    for line in lines[start + 2:]:
        if not line.strip():
            break
        names += line.split()
    return names


def body(path):
    """A data file without its first line (which names the timestep)."""
    return path.read_text().split("\n", 1)[1]


@pytest.mark.parametrize("flag", ["-h", "-help"])
@pytest.mark.parametrize("nprocs", [1, 2])
def test_help_lists_the_styles_among_lammps_own(tmp_path, flag, nprocs):
    proc = lmp_bedload([flag], tmp_path, nprocs)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    fixes = help_section(proc.stdout, "* Fix styles")
    pairs = help_section(proc.stdout, "* Pair styles")
    assert set(FIXES) <= set(fixes) and "nve" in fixes
    assert set(PAIRS) <= set(pairs) and "lj/cut" in pairs
    for names in (fixes, pairs):    # in alphabetical place, once each
        for name in FIXES + PAIRS:
            if name in names:
                k = names.index(name)
                assert names.count(name) == 1 and names[k - 1] < name < names[k + 1]
    assert proc.stdout.count("* Fix styles") == 1    # help printed by rank 0 only
    assert not (tmp_path / "log.lammps").exists()    # as LAMMPS's own -h


@pytest.fixture(scope="module")
def restart(tmp_path_factory):
    """A folder with scene.restart (naming every BEDLOAD style but converge) and the data
    file the same run wrote, reference.data."""
    folder = tmp_path_factory.mktemp("restart")
    (folder / "in.scene").write_text(SCENE)
    runner.run("lmp_bedload", folder / "in.scene")
    return folder


@pytest.mark.parametrize("flag,nprocs", [("-restart2data", 1), ("-r2data", 1),
                                         ("-restart2data", 2)])
def test_restart2data_writes_the_data_file_of_the_run(restart, flag, nprocs):
    out = f"converted{flag}{nprocs}.data"
    proc = lmp_bedload([flag, "scene.restart", out, "pair", "ij", "-log", "none"], restart,
                       nprocs)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "restoring pair style bedload/restitution from restart" in proc.stdout
    assert (restart / out).read_text() == (restart / "reference.data").read_text()


def test_restart2data_default_writes_atoms_and_pair_coeffs(restart):
    proc = lmp_bedload(["-restart2data", "scene.restart", "plain.data", "-log", "none"], restart)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    text = (restart / "plain.data").read_text()
    assert "3 atoms" in text and "Atoms # sphere" in text and "Velocities" in text
    coeffs = text.split("Pair Coeffs # bedload/restitution\n\n")[1].split("\n\n")[0]
    assert coeffs.splitlines() == ["1 0.8 0.6", "2 0.5 0.9"]


def test_converted_data_file_reads_back(restart):
    proc = lmp_bedload(["-r2data", "scene.restart", "back.data", "pair", "ij", "-log", "none"],
                       restart)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (restart / "in.back").write_text(READ_BACK.format(data="back.data"))
    out = runner.run("lmp_bedload", restart / "in.back").stdout
    assert "3 atoms" in out and "Loop time" in out
    again = body(restart / "again.data")
    assert again == body(restart / "back.data")
    assert all(line in again for line in COEFFS)
