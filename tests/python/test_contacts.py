"""Enduring contacts (issue 11): the contact solve of pair bedload/restitution with its
default settings. 2000 grains landing together on the flat bed in 3d come to rest as a
layer; a 2d pile of 500 grains on the regular bed stays at rest; a dense 3d cluster keeps
the solve's guarantees (energy never gained, momentum, overlaps, the same results on 1, 2
and 4 ranks); a step that cannot meet the tolerance is warned about and counted."""

import math
import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from bedload import runner
from bedload.readers import read_frames
from conftest import REPO, thermo_table
from scenes import D, instance, script, sorted_by_id, write_data

TOLERANCE = 0.01          # the pair's default overlap tolerance, fraction of d
ROUND_OFF = 1e-6          # of d, positions printed with 10 digits
ENERGY_ROUND_OFF = 1e-12


def worst_overlap(x, box, periodic):
    """Largest overlap of two grains (fraction of d) with periodic axes as given."""
    lengths = box[:, 1] - box[:, 0]
    shifted = x - box[:, 0]
    boxsize = [lengths[k] if periodic[k] else 1e9 for k in range(x.shape[1])]
    tree = cKDTree(np.mod(shifted, boxsize) if all(periodic) else
                   np.where(periodic, np.mod(shifted, lengths), shifted), boxsize=boxsize)
    pairs = tree.query_pairs(D * 0.999999, output_type="ndarray")
    if len(pairs) == 0:
        return 0.0
    d = np.asarray(tree.data)
    delta = d[pairs[:, 0]] - d[pairs[:, 1]]
    for k in range(x.shape[1]):
        if periodic[k]:
            delta[:, k] -= np.round(delta[:, k] / lengths[k]) * lengths[k]
    return float(np.max(1 - np.linalg.norm(delta, axis=1) / D))


@pytest.mark.slow
def test_3d_landing_comes_to_rest_within_the_tolerance(tmp_path):
    # examples/contacts/in.landing3d: 10 x 10 x 20 grains (spacing 1.1 d) released in still
    # water over the flat bed, 1.5 s at the Eq. 7 step of run 3, default pair settings
    script = REPO / "examples" / "contacts" / "in.landing3d"
    out = runner.run("lmp_bedload", script, variables={
        "bl_potentials": REPO / "potentials", "out": tmp_path, "t_end": 1.5},
        extra_args=("-log", str(tmp_path / "log.lammps"))).stdout
    header, rows = thermo_table(out)
    col = {name: k for k, name in enumerate(header)}
    ke = rows[:, col["c_ke"]]
    # no step over the tolerance (the pair's count), no energy redo needed beyond a few
    assert rows[-1, col["c_pair[10]"]] == 0
    assert np.all(rows[:, col["c_pair[9]"]] <= TOLERANCE * (1 + 1e-9))
    # bounded work per step: iterations at most the cap (1000) in each phase, reported
    assert np.all(rows[:, col["c_pair[7]"]] <= 1000) and np.all(rows[:, col["c_pair[8]"]] <= 1000)
    assert rows[-1, col["c_pair[6]"]] > 4000    # a resting network of contacts
    # comes to rest: the kinetic energy falls by more than 1000x from its peak and keeps
    # falling over the last half second (no creep)
    peak = ke.max()
    assert ke[-1] < 1e-3 * peak
    late = ke[rows[:, col["Time"]] > 1.0]
    assert late.mean() < 1e-3 * peak
    frames = read_frames(tmp_path / "landing3d.dump")
    final = frames[-1]
    x = np.column_stack([final["x"], final["y"], final["z"]])
    assert np.all(np.isfinite(x)) and len(x) == 2000
    assert worst_overlap(x, final.box, (True, False, True)) <= TOLERANCE + ROUND_OFF
    assert x[:, 1].min() >= D / 2 - ROUND_OFF    # on or above the bed
    # a layer: settled to the bottom, about (2000 grains) / (random packing) high
    assert x[:, 1].max() < 8.0
    summary = out[out.index("BEDLOAD landing3d:"):]
    assert "steps that missed the overlap tolerance 0" in summary


PILE = """read_data {data} add append
neighbor 0.5 bin
pair_style bedload/restitution
pair_coeff * * 0.8 0.8
fix fluid all bedload/drag fluid 1.0 0.01 addedmass 0.5 weight 980 0 -1 0 flow uniform 0 0 0
fix bed all bedload/wall regular diameter 0.5 plane 0.0 restitution 0.7 0.4
fix 2d all enforce2d
compute pair all pair bedload/restitution
compute ke all ke
thermo_style custom step c_ke c_pair[3] c_pair[6] c_pair[7] c_pair[8] c_pair[9] c_pair[10]
thermo_modify norm no
thermo 100
timestep 7.3e-4
"""


def pile_data(path, rows=10, base=55, count=500, length=40.0):
    """A trapezoid of hexagonally packed grains sitting in the pockets of the regular bed
    (bed grains at x = d/2 + k d, y = 0; pockets at x = k d), rows started 0.1% apart."""
    gap = 1.001
    sites = []
    for k in range(rows):
        y = math.sqrt(0.75) * D * (k + 1) * gap
        for i in range(base - k):
            sites.append(((1.0 + 0.5 * k + i) * D, y))
    sites = sites[:count]
    write_data(path, "pile", ((0, length), (-1, 20), (-D / 2, D / 2)), sites, density=2.65,
               digits=12)
    return len(sites)


def test_2d_pile_on_the_regular_bed_stays_at_rest(tmp_path):
    count = pile_data(tmp_path / "pile.data")
    assert count == 500
    lmp = instance()
    try:
        lmp.commands_string(script(PILE.format(data=tmp_path / "pile.data"), box=(0, 40.0, -1, 20),
                                   boundary="p f p", ghost_velocities=True, material=False))
        lmp.command("run 1000")    # settles onto the bed (0.73 s)
        x0 = sorted_by_id(lmp, lmp.numpy.extract_atom("x")[:, :2]).copy()
        energies, worst = [], 0.0
        for _ in range(20):
            lmp.command("run 50 pre no post no")
            energies.append(lmp.extract_compute("ke", 0, 0))
            worst = max(worst, lmp.extract_compute("pair", 0, 1)[8])
            assert lmp.extract_compute("pair", 0, 1)[9] == 0    # no step over the tolerance
        x1 = sorted_by_id(lmp, lmp.numpy.extract_atom("x")[:, :2])
        mass = lmp.numpy.extract_atom("rmass")[:count]
        assert np.all(np.isfinite(x1))
        # at rest: over 1000 more steps the median grain moves by less than 0.1% of d and
        # none by more than 2% (measured: median 1e-4 d, at most 1.0% d, top-row grains at
        # the pile's edges), kinetic energy at the level of one step of gravity per grain
        moved = np.linalg.norm(x1 - x0, axis=1)
        assert np.median(moved) < 1e-3 * D and moved.max() < 2e-2 * D
        assert max(energies) < 0.5 * mass.sum() * (980 * 7.3e-4) ** 2
        assert worst <= TOLERANCE * (1 + 1e-9)
        assert worst_overlap(x1, np.array([[0, 40.0], [-1, 20]]), (True, False)) \
            <= TOLERANCE + ROUND_OFF
    finally:
        lmp.close()


CLUSTER3D = """neighbor 0.5 bin
pair_style bedload/restitution
pair_coeff * * 0.7 0.5
fix fluid all bedload/drag fluid 1.0 0.01 drag off addedmass 0
compute p all pair bedload/restitution
compute ke all ke
variable px equal mass(all)*vcm(all,x)
variable py equal mass(all)*vcm(all,y)
variable pz equal mass(all)*vcm(all,z)
thermo_style custom step c_ke v_px v_py v_pz c_p[1] c_p[6] c_p[7] c_p[9] c_p[10] c_p[12]
thermo_modify format float %.17g norm no
thermo 1
timestep 1e-3
run 20
write_dump all custom final.dump id x y z vx vy vz modify sort id format float %.17g
"""


def write_cluster3d(path, side=6, spacing=0.505, box=4.0, seed=11):
    """side^3 grains nearly touching in a periodic box, random velocities: every grain in
    contact with its neighbours, so the rounds run out and the solve does the rest."""
    rng = np.random.default_rng(seed)
    grid = (np.arange(side) + 0.5) * spacing
    pts = np.array([(a, b, c) for a in grid for b in grid for c in grid])
    vel = rng.normal(0.0, 10.0, pts.shape)
    write_data(path, "cluster", ((0, box), (0, box), (0, box)), pts, vel, density=2.65)


def run_cluster3d(tmp_path, name, nprocs=1, sort="1000 0.0"):
    folder = tmp_path / name
    folder.mkdir()
    write_cluster3d(folder / "cluster.data")
    (folder / "in.cluster").write_text(script(CLUSTER3D, data="cluster.data", dimension=3,
                                              sort=sort, ghost_velocities=True))
    out = runner.run("lmp_bedload", folder / "in.cluster", nprocs=nprocs).stdout
    return thermo_table(out), read_frames(folder / "final.dump")[-1]


@pytest.mark.mpi
def test_dense_3d_cluster_guarantees_and_rank_independence(tmp_path):
    (header, rows), ref = run_cluster3d(tmp_path, "np1")
    col = {name: k for k, name in enumerate(header)}
    ke, p = rows[:, col["c_ke"]], rows[:, [col["v_px"], col["v_py"], col["v_pz"]]]
    assert rows[1, col["c_p[6]"]] > 50    # the first step's solve ran on a dense network
    # kinetic energy never gained by a collision step; momentum conserved (no bed, no drag)
    assert np.all(np.diff(ke) <= ENERGY_ROUND_OFF * ke[:-1])
    assert ke[-1] < 0.5 * ke[0]
    assert np.max(np.abs(p - p[0])) <= 1e-11 * np.abs(ke[0]) ** 0.5 * 10 + 1e-11
    # at the end of every step no pair over the tolerance
    assert np.all(rows[:, col["c_p[9]"]] <= TOLERANCE * (1 + 1e-9))
    assert rows[-1, col["c_p[10]"]] == 0
    x = np.column_stack([ref["x"], ref["y"], ref["z"]])
    assert worst_overlap(x, np.array([[0, 4.0]] * 3), (True, True, True)) \
        <= TOLERANCE + ROUND_OFF
    # the same on 2 and 4 ranks and in other atom orders, to round-off
    for name, nprocs, sort in (("np2", 2, "1000 0.0"), ("np4", 4, "1000 0.0"),
                               ("nosort", 1, "0 0.0")):
        (_, other), frame = run_cluster3d(tmp_path, name, nprocs=nprocs, sort=sort)
        np.testing.assert_array_equal(other[:, col["c_p[1]"]], rows[:, col["c_p[1]"]])
        np.testing.assert_allclose(frame.data, ref.data, rtol=1e-8, atol=1e-8)


def test_a_step_over_the_tolerance_is_warned_about_and_counted(tmp_path):
    # one iteration per phase cannot resolve the landing: every such step is counted,
    # and the run ends with one warning that gives the count
    script = REPO / "examples" / "contacts" / "in.landing3d"
    out = runner.run("lmp_bedload", script, variables={
        "bl_potentials": REPO / "potentials", "out": tmp_path, "t_end": 0.4, "nx": 6,
        "nz": 6, "layers": 9, "iterations": 1},
        extra_args=("-log", str(tmp_path / "log.lammps"))).stdout
    warnings = re.findall(r"WARNING: pair bedload/restitution: (\d+) step\(s\) of the run", out)
    assert len(warnings) == 1
    counted = re.search(r"steps that missed the overlap tolerance (\d+)", out)
    assert int(warnings[0]) == int(counted.group(1)) > 0
