"""bench/wallclock.py, the wall-clock cost of each effect on the main job's stage-2 starts:
its pieces against their definitions, and one small run end to end (times are not
checked: only that each case ran the steps and grains it reports, and that LAMMPS's timer
sections it reads add up to the loop time)."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import wallclock  # bench/, on pytest.ini's pythonpath
from bedload import datafile, model, paths

REPO = paths.root()


def test_slab_start_keeps_every_grain_and_spreads_it_over_the_slab(tmp_path):
    case = model.case(3)
    rng = np.random.default_rng(1)
    count = 50
    xy = np.column_stack([np.arange(count) * 1.1 * case.d, rng.random(count) * 5.0])
    uv = rng.normal(size=(count, 2))
    flat = datafile.write_spheres(tmp_path / "flat.data", "2d", ((0, 60.0), (-case.d, 8.0),
                                  (-case.d / 2, case.d / 2)), xy, case.d, case.s * case.rho,
                                  velocities=uv)
    slab = wallclock.slab_start(flat, tmp_path / "slab.data", case)
    text = slab.read_text()
    assert f"0.0 {wallclock.SLAB_WIDTH * case.d!r} zlo zhi" in text
    atoms = np.array([line.split() for line in
                      text.split("Atoms # sphere")[1].split("Velocities")[0].strip().splitlines()],
                     dtype=float)
    velocities = np.array([line.split() for line in
                           text.split("Velocities")[1].strip().splitlines()], dtype=float)
    np.testing.assert_array_equal(atoms[:, 0], np.arange(1, count + 1))
    np.testing.assert_array_equal(atoms[:, 4:6], xy)
    np.testing.assert_array_equal(velocities[:, 1:3], uv)
    assert np.all(atoms[:, 2] == case.d) and np.all(atoms[:, 3] == case.s * case.rho)
    z = atoms[:, 6]
    assert z.min() >= 0.0 and z.max() < wallclock.SLAB_WIDTH * case.d
    assert np.ptp(z) > 0.5 * wallclock.SLAB_WIDTH * case.d    # spread, not one plane


def test_hooke_stiffness_gives_a_contact_of_twenty_steps():
    for run in (1, 3, 5):
        case = model.case(run)
        mass = case.s * case.rho * math.pi / 6 * case.d ** 3
        contact_time = math.pi * math.sqrt(mass / (2 * wallclock.hooke_stiffness(case)))
        assert contact_time == pytest.approx(20 * case.dt_eq7, rel=1e-12)


def test_each_case_enables_the_styles_it_names():
    case = model.case(3)
    scripts = {name: wallclock.script(case, "start.data", 2, "regular", effects, 5, 10)
               for name, effects in wallclock.CASES}
    floor = scripts[wallclock.FLOOR]
    assert "nve/sphere" in floor and "enforce2d" in floor and "bedload" not in floor
    drag = scripts[wallclock.DRAG_LOG]
    assert "bedload/drag" in drag and "flow log" in drag and "bedload/wall" not in drag
    assert "nve/sphere" not in drag    # the drag fix integrates the grains itself
    full = scripts[wallclock.FULL]
    for style in ("bedload/drag", "bedload/wall regular", "bedload/restitution", "enforce2d"):
        assert style in full
    # every case: in.bedload's neighbor settings, the same for LAMMPS's references
    for text in scripts.values():
        assert f"neighbor {case.d!r} bin" in text and f"binsize {2 * case.d!r}" in text
        assert "neigh_modify delay 0 every 1 check yes" in text
    three_d = wallclock.script(case, "slab.data", 3, "flat", wallclock.CASES[8][1], 5, 10)
    assert "enforce2d" not in three_d and "dimension 3" in three_d


@pytest.mark.slow
def test_a_small_run_reports_its_cases_steps_and_lammps_sections(tmp_path):
    out = tmp_path / "wallclock"
    steps = 20
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    proc = subprocess.run(
        [sys.executable, str(REPO / "bench" / "wallclock.py"), "--rounds", "1", "--scenes", "3",
         "3d", "--grains", "200", "--single-grains", "100", "--single-blocks", "1",
         "--warmup", "10", "--steps", str(steps), "--glass", "--glass-steps", "20",
         "--out", str(out)], cwd=REPO, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = json.loads((out / "wallclock.json").read_text())
    assert results["steps"] == steps
    init = out / "starts" / "run3" / "multi" / "init.data"
    grains = int(init.read_text().split(" atoms")[0].split()[-1])
    assert results["grains"] == {"3": grains, "3d": grains}
    for scene in ("3", "3d"):
        best = results["scenes"][scene]["best_s"]
        assert list(best) == [name for name, _ in wallclock.CASES]
        for name, seconds in best.items():
            assert seconds > 0.0
            sections = results["scenes"][scene]["sections_s"][name]
            assert set(wallclock.SECTIONS) <= set(sections)
            # LAMMPS's breakdown covers the loop (to its printed digits)
            assert sum(sections.values()) == pytest.approx(seconds, rel=0.02, abs=2e-4)
    per_second = results["per_simulated_second"]["best"]
    assert len(per_second) == 2 and all(v > 0.0 for v in per_second.values())
    table = (out / "wallclock.md").read_text()
    assert f"## run 3: {grains} grains" in table and "## 3d slab" in table
