"""fix bedload/drag driven by input scripts from a shell: bad input, MPI ranks, restart,
`clear`, and the same results through lmp_bedload and through `plugin load`."""

import os

import numpy as np
import pytest

from bedload import runner
from bedload.readers import read_frames
from conftest import example_copy, expect_lammps_error
from scenes import D, instance, script, write_data


def write_script(tmp_path, body, style="sphere", name="in.test"):
    """One grain in a 20 cm box (an atom style without radius: of unit mass), then `body`."""
    path = tmp_path / name
    path.write_text(script(body, grains=[(10, 10)], box=(0, 20, 0, 20), atom_style=style,
                           material=True if style == "sphere" else "mass 1 1.0"))
    return path


FIX = "fix f all bedload/drag"
BAD_INPUT = [
    # (id, fix arguments or whole body, expected fragment of the error message)
    ("no-fluid", f"{FIX} weight 980 0 -1 0", "keyword 'fluid rho nu' is required"),
    ("fluid-missing-value", f"{FIX} fluid 1.0", "keyword 'fluid' needs 2 value(s)"),
    ("fluid-rho", f"{FIX} fluid -1 0.01", "density rho must be a finite number > 0, got '-1'"),
    ("fluid-nu", f"{FIX} fluid 1 0", "kinematic viscosity nu must be a finite number > 0, got '0'"),
    ("fluid-not-a-number", f"{FIX} fluid water 0.01", "got 'water'"),
    ("drag-negative", f"{FIX} fluid 1 0.01 drag -0.4 24", "CDinf must be a finite number >= 0, got '-0.4'"),
    ("drag-zero", f"{FIX} fluid 1 0.01 drag 0 0", "not both 0"),
    ("drag-missing", f"{FIX} fluid 1 0.01 drag 0.4", "keyword 'drag' needs 2 value(s)"),
    ("addedmass", f"{FIX} fluid 1 0.01 addedmass -0.5", "CM must be a finite number >= 0, got '-0.5'"),
    ("weight-g", f"{FIX} fluid 1 0.01 weight 0 0 -1 0", "gravity g must be a finite number > 0, got '0'"),
    ("weight-direction", f"{FIX} fluid 1 0.01 weight 980 0 0 0", "non-zero direction"),
    ("weight-2d-z", f"{FIX} fluid 1 0.01 weight 980 0 0 -1", "must have gz = 0 in 2d"),
    ("weight-missing", f"{FIX} fluid 1 0.01 weight 980", "keyword 'weight' needs 4 value(s)"),
    ("flow-no-style", f"{FIX} fluid 1 0.01 flow", "needs a style"),
    ("flow-unknown", f"{FIX} fluid 1 0.01 flow parabolic 1", "unknown flow style 'parabolic'"),
    ("flow-uniform-2d-z", f"{FIX} fluid 1 0.01 flow uniform 1 0 1", "needs Uz = 0 in 2d"),
    ("flow-log-missing", f"{FIX} fluid 1 0.01 flow log 9.4 0.4", "needs 4 value(s)"),
    ("flow-log-ustar", f"{FIX} fluid 1 0.01 flow log -9.4 0.4 0.5 0", "ustar must be a finite number >= 0"),
    ("flow-log-kappa", f"{FIX} fluid 1 0.01 flow log 9.4 0 0.5 0", "kappa must be a finite number > 0"),
    ("flow-log-ks", f"{FIX} fluid 1 0.01 flow log 9.4 0.4 -1 0", "roughness ks must be a finite number > 0"),
    ("flow-log-datum", f"{FIX} fluid 1 0.01 flow log 9.4 0.4 0.5 25", "below the top of the box"),
    ("flow-variable-token", f"{FIX} fluid 1 0.01 flow variable U NULL NULL", "v_name or NULL"),
    ("flow-variable-2d-z", f"{FIX} fluid 1 0.01 flow variable NULL NULL v_w", "NULL for Uz in 2d"),
    ("flow-variable-missing", f"{FIX} fluid 1 0.01 flow variable v_nothere NULL NULL\nrun 1",
     "variable 'nothere' for keyword 'flow variable' not found"),
    ("flow-variable-style", f"variable s string abc\n{FIX} fluid 1 0.01 flow variable v_s NULL "
     "NULL\nrun 1", "must be equal- or atom-style"),
    ("axes-same", f"{FIX} fluid 1 0.01 axes x x", "two different axes"),
    ("axes-2d-z", f"{FIX} fluid 1 0.01 axes x z", "must use x and y in 2d"),
    ("unknown-keyword", f"{FIX} fluid 1 0.01 viscosity 3", "unknown keyword 'viscosity'"),
    ("respa", f"{FIX} fluid 1 0.01\nrun_style respa 2 2\nrun 1", "does not support run_style respa"),
]


@pytest.mark.parametrize("case", BAD_INPUT, ids=[c[0] for c in BAD_INPUT])
def test_bad_input_is_a_clear_error(tmp_path, lammps_runner, case):
    _, body, fragment = case
    error = expect_lammps_error(lammps_runner, write_script(tmp_path, body + "\nrun 0\n"), fragment)
    assert error.startswith("ERROR: fix bedload/drag") or "Expected floating" in error


def test_atom_style_without_radius_is_an_error(tmp_path, lammps_runner):
    expect_lammps_error(lammps_runner,
                        write_script(tmp_path, f"{FIX} fluid 1 0.01\n", style="atomic"),
                        "requires per-atom radius and mass (atom_style sphere)")


def test_point_particle_is_an_error(tmp_path, lammps_runner):
    body = f"set type 1 diameter 0.0\n{FIX} fluid 1 0.01\nrun 0\n"
    expect_lammps_error(lammps_runner, write_script(tmp_path, body),
                        "needs radius > 0 and mass > 0")


# ---------------------------------------------------------------------------
# A deterministic many-grain scene: grains in the log-law flow, settling through a
# periodic box (no bed yet), written with full precision. The grains come from a data
# file so that their ids do not depend on the number of ranks.
SCENE = script("""fix fluid all bedload/drag fluid 1.0 0.01 addedmass 0.5 weight 980 0 -1 0 &
    flow log 13.6 0.4 0.5 0.0
fix 2d all enforce2d
timestep 0.002
thermo 100
thermo_style custom step f_fluid[1] f_fluid[2] f_fluid[5]
run ${nsteps}
write_dump all custom final.dump id x y vx vy ix iy f_fluid[1] f_fluid[4] &
    modify sort id format float %.17g
""", data="grains.data", comm_cutoff=1.0, prelude="variable nsteps index 400")


def write_grains(path, count=300, seed=12345, box=(40.0, 20.0)):
    """A data file of `count` grains of the reference material at random positions."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform((0, 0), box, size=(count, 2))
    vel = rng.normal(0.0, 10.0, size=(count, 2))
    write_data(path, "BEDLOAD test grains", ((0, box[0]), (0, box[1]), (-D / 2, D / 2)), xy, vel)


def run_scene(tmp_path, which, nprocs, name, variables=None, text=SCENE):
    folder = tmp_path / name
    folder.mkdir()
    path = folder / "in.scene"
    path.write_text(text)
    write_grains(folder / "grains.data")
    runner.run(which, path, nprocs=nprocs, variables=variables)
    return read_frames(folder / "final.dump")[-1]


def unwrapped(frame, box=(40.0, 20.0)):
    return np.column_stack([frame["x"] + frame["ix"] * box[0], frame["y"] + frame["iy"] * box[1]])


@pytest.mark.mpi
def test_one_and_two_ranks_give_the_same_trajectories(tmp_path):
    one = run_scene(tmp_path, "lmp_bedload", 1, "np1")
    two = run_scene(tmp_path, "lmp_bedload", 2, "np2")
    assert one.data.shape == two.data.shape == (300, 9)
    np.testing.assert_allclose(unwrapped(one), unwrapped(two), rtol=0, atol=1e-12)
    for column in ("vx", "vy", "f_fluid[1]", "f_fluid[4]"):
        np.testing.assert_allclose(one[column], two[column], rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("other", ["plugin", "intree"])
def test_every_build_gives_the_same_results_as_lmp_bedload(tmp_path, other):
    if not runner.available(other):
        if os.environ.get("BEDLOAD_REQUIRE_ALL_BUILDS") == "1":
            pytest.fail(f"runner {other} is not built")
        pytest.skip(f"runner {other} is not built (scripts/build-lammps-{other}.sh)")
    ours = run_scene(tmp_path, "lmp_bedload", 1, "lmp_bedload")
    theirs = run_scene(tmp_path, other, 1, other)
    np.testing.assert_array_equal(ours.data, theirs.data)


RESTART = SCENE.replace("run ${nsteps}", "run 200\nwrite_restart half.restart\nrun 200")
CONTINUED = """units cgs
read_restart half.restart
neigh_modify delay 0 every 1 check yes
comm_modify cutoff 1.0
fix fluid all bedload/drag fluid 1.0 0.01 addedmass 0.5 weight 980 0 -1 0 &
    flow log 13.6 0.4 0.5 0.0
fix 2d all enforce2d
timestep 0.002
run 200
write_dump all custom final.dump id x y vx vy ix iy f_fluid[1] f_fluid[4] &
    modify sort id format float %.17g
"""


def test_restarted_run_equals_uninterrupted_run(tmp_path):
    whole = run_scene(tmp_path, "lmp_bedload", 1, "whole")
    folder = tmp_path / "restart"
    folder.mkdir()
    (folder / "in.first").write_text(RESTART)
    write_grains(folder / "grains.data")
    runner.run("lmp_bedload", folder / "in.first")
    (folder / "in.second").write_text(CONTINUED)
    (folder / "final.dump").unlink()
    runner.run("lmp_bedload", folder / "in.second")
    continued = read_frames(folder / "final.dump")[-1]
    np.testing.assert_array_equal(whole.data, continued.data)


CLEAR = """units cgs
atom_style sphere
neigh_modify delay 0 every 1 check yes
region box block 0 10 0 10 0 10
create_box 1 box
fix f all nve
clear
""" + SCENE.replace("variable nsteps index 400\n", "")


def test_styles_survive_clear(tmp_path, lammps_runner):
    """lmp_bedload re-registers after `clear`; with the plugin, LAMMPS unloads plugins on
    `clear`, so the script loads it again (documented)."""
    text = CLEAR
    if lammps_runner == "plugin":
        text = CLEAR.replace("clear\n", f"clear\nplugin load {runner.plugin_path()}\n")
    frame = run_scene(tmp_path, lammps_runner, 1, "clear", variables={"nsteps": 50},
                      text="variable nsteps index 400\n" + text)
    assert frame.data.shape == (300, 9)


def test_python_registration_survives_clear():
    import bedload
    before = bedload.clear_hook_count()
    lmp = instance()
    lmp.commands_string("units cgs\natom_style sphere\nregion b block 0 1 0 1 0 1\n"
                        "create_box 1 b\nclear\nunits cgs\natom_style sphere\n"
                        "region b block 0 1 0 1 0 1\ncreate_box 1 b\n"
                        "fix f all bedload/drag fluid 1.0 0.01\nrun 0 post no")
    assert bedload.clear_hook_count() == before + 1
    assert lmp.has_id("fix", "f")
    lmp.close()


def example_numbers(output):
    import re
    lines = [line for line in output.splitlines() if line.startswith("BEDLOAD drag example")]
    assert len(lines) == 2, output[-3000:]
    return lines, [float(v) for v in re.findall(r"(-?\d+\.\d+(?:e[-+]\d+)?)", " ".join(lines))]


def test_drag_example_through_both_runners(lammps_runner, tmp_path):
    example = example_copy(tmp_path, "drag", "in.drag")
    proc = runner.run(lammps_runner, example)
    lines, numbers = example_numbers(proc.stdout)
    settled, root, rel_error, _height, u1, U1, u4, U4 = numbers
    assert abs(settled - root) / root < 1e-3 and rel_error < 1e-3
    assert abs(u1 - U1) / U1 < 1e-3 and abs(u4 - U4) / U4 < 1e-3
    if lammps_runner != "lmp_bedload":
        reference, _ = example_numbers(runner.run("lmp_bedload", example).stdout)
        assert lines == reference


def test_drag_example_from_python(monkeypatch, tmp_path):
    example = example_copy(tmp_path, "drag", "in.drag")
    monkeypatch.chdir(example.parent)
    lmp = instance()
    lmp.file(str(example))
    assert lmp.get_natoms() == 4
    u1 = lmp.extract_variable("u1")
    U1 = lmp.extract_variable("U1")
    assert abs(u1 - U1) / U1 < 1e-3
    lmp.close()
