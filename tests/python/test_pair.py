"""pair bedload/restitution (+ fix bedload/collisions) through real LAMMPS: binary collisions
against Eq. 4, back-interpolated contact, Newton's cradle, dense clusters, overlapping
starts, the bed squeeze, MPI ranks, restart and bad input."""

import math

import numpy as np
import pytest

from bedload import runner
from bedload.readers import read_frames
from conftest import closing_factory, example_copy, expect_lammps_error, thermo_table
from scenes import (D, NU, RHO, LammpsScene, instance, script, sorted_by_id,
                    write_data)

RTOL = 1e-12    # binary collisions of straight-moving grains are exact
FLUID = f"fluid {RHO} {NU}"


class Grains(LammpsScene):
    """Grains moving freely (fix bedload/drag with drag off: straight lines unless weight)."""

    def __init__(self, tmp_path, grains, coeffs="* * 0.8 0.8", pair_args="", drag="drag off",
                 dt=1e-3, box=(0.0, 20.0, 0.0, 20.0), boundary="p p p", extra="",
                 densities=None, diameters=None):
        self.events_path = tmp_path / "collisions.txt"
        super().__init__(script(
            f"pair_style bedload/restitution {pair_args}", f"pair_coeff {coeffs}",
            f"fix fluid all bedload/drag {FLUID} {drag}",
            f"fix coll all bedload/collisions events {self.events_path} 1",
            "fix 2d all enforce2d", "compute p all pair bedload/restitution", f"timestep {dt}",
            extra, "run 0 post no", grains=grains, box=box, boundary=boundary,
            ghost_velocities=True, densities=densities, diameters=diameters))

    def pair(self, index):
        return self.lmp.extract_compute("p", 0, 1)[index]

    def masses(self):
        return sorted_by_id(self.lmp, self.lmp.numpy.extract_atom("rmass"))

    def events(self):
        self.lmp.command("run 0 post no")
        data = np.loadtxt(self.events_path, ndmin=2)
        return data

    def kinetic(self):
        _, v = self.state()
        return 0.5 * np.sum(self.masses()[:, None] * v ** 2)

    def max_overlap(self):
        x, _ = self.state()
        n = len(x)
        worst = 0.0
        for i in range(n):
            d = x[i + 1:] - x[i]
            d[:, 0] -= np.round(d[:, 0] / 20.0) * 20.0
            d[:, 1] -= np.round(d[:, 1] / 20.0) * 20.0
            if len(d):
                worst = max(worst, np.max(D - np.linalg.norm(d[:, :2], axis=1)) / D)
        return worst


@pytest.fixture
def grains(tmp_path):
    yield from closing_factory(lambda *a, **k: Grains(tmp_path, *a, **k))


def collision_matrix(phi, e, f):
    c2, s2 = math.cos(phi) ** 2, math.sin(phi) ** 2
    xi1, xi2 = (1 + e) * c2 + (1 - f) * s2, (1 - e) * c2 + (1 + f) * s2
    xi3, xi4 = (1 + e) * s2 + (1 - f) * c2, (1 - e) * s2 + (1 + f) * c2
    lam = (e + f) * math.cos(phi) * math.sin(phi)
    return 0.5 * np.array([[xi1, lam, xi2, -lam], [lam, xi3, -lam, xi4],
                           [xi2, -lam, xi1, lam], [-lam, xi4, lam, xi3]])


@pytest.mark.parametrize("offset", [-0.7, -0.5, -0.26, -0.1, 0.0, 0.15])    # y offset at t = 0
@pytest.mark.parametrize("e,f", [(0.8, 0.8), (0.5, 1.0), (1.0, 0.3)])
def test_binary_collision_equals_matrix_of_eq4(grains, offset, e, f):
    """Equal grains, head-on to grazing: the outgoing velocities are the matrix of Eq. 4."""
    g = grains([(5.0, 10.0 + offset, 10.0, 1.0), (8.0, 10.0, -10.0, -1.0)], coeffs=f"* * {e} {f}")
    g.run(300)
    ev = g.events()
    assert len(ev) == 1
    _, v = g.state()
    before = np.array([10.0, 1.0, -10.0, -1.0])
    # contact geometry: relative position at contact from the event file velocities/time
    t = ev[0, 1]
    r = np.array([5.0 - 8.0 + 20.0 * t, offset + 2.0 * t])
    phi = math.atan2(-r[0], r[1])
    expected = collision_matrix(phi, e, f) @ before
    np.testing.assert_allclose([v[0, 0], v[0, 1], v[1, 0], v[1, 1]], expected, rtol=1e-10,
                               atol=1e-10)
    np.testing.assert_allclose(ev[0, 13:15], expected[:2], rtol=1e-10, atol=1e-10)
    assert np.linalg.norm(r) == pytest.approx(D, rel=1e-10)


def test_restitution_ratios_momentum_unequal_masses(grains):
    e, f = 0.6, 0.7
    g = grains([(5.0, 10.15, 12.0, 0.5), (7.0, 10.0, -4.0, -0.5)], coeffs=f"* * {e} {f}",
               densities=[2.6, 7.8])
    m = g.masses()
    # inertial masses: fix bedload/drag's added mass (C_M = 0.5, rho) is in every impulse
    inertia = m + 0.5 * RHO * math.pi / 6 * D ** 3
    x0, v0 = g.state()
    g.run(300)
    x, v = g.state()
    ev = g.events()
    assert len(ev) == 1 and m[1] / m[0] == pytest.approx(3.0, rel=1e-12)
    t = ev[0, 1]
    r = (x0[0, :2] + v0[0, :2] * t) - (x0[1, :2] + v0[1, :2] * t)
    n = r / np.linalg.norm(r)
    assert np.linalg.norm(r) == pytest.approx(D, rel=1e-10)
    w0, w1 = v0[0, :2] - v0[1, :2], v[0, :2] - v[1, :2]
    assert w1 @ n == pytest.approx(-f * (w0 @ n), rel=1e-10)
    t_hat = np.array([-n[1], n[0]])
    assert w1 @ t_hat == pytest.approx(e * (w0 @ t_hat), rel=1e-10)
    np.testing.assert_allclose(inertia @ v, inertia @ v0, rtol=1e-13, atol=1e-12)


def test_back_interpolated_contact_equals_linear_motion(grains):
    x1, x2, u1, u2, dt = 5.0, 8.0, 13.0, -7.0, 1.3e-3
    g = grains([(x1, 10.1, u1, 0.0), (x2, 10.0, u2, 0.0)], dt=dt)
    g.run(400)
    ev = g.events()
    # exact: (x1 - x2) + (u1 - u2) t = -sqrt(d^2 - 0.1^2)
    t = (-math.sqrt(D * D - 0.01) - (x1 - x2)) / (u1 - u2)
    assert ev[0, 1] == pytest.approx(t, rel=RTOL)
    # contact point: grain 2's centre at contact plus r_2 along n
    c2 = np.array([x2 + u2 * t, 10.0])
    n = (np.array([x1 + u1 * t, 10.1]) - c2) / D
    np.testing.assert_allclose(ev[0, 4:6], c2 + 0.5 * D * n, rtol=RTOL)


def test_newtons_cradle(grains):
    """A line of 8 touching grains struck at one end: the impulse runs down the line within
    one step; no NaN, no overlap, energy never gained, bounded rounds."""
    line = [(5.0 + D * k * 1.0000001, 10.0, 0.0, 0.0) for k in range(8)]
    g = grains([(3.0, 10.0, 20.0, 0.0)] + line, coeffs="* * 1.0 1.0")
    energy = g.kinetic()
    rounds = []
    for _ in range(200):
        g.run(1)
        assert g.kinetic() <= energy * (1 + 1e-12)
        energy = g.kinetic()
        rounds.append(g.pair(2))
        assert g.max_overlap() <= 0.01 + 1e-9
    _, v = g.state()
    assert np.all(np.isfinite(v))
    # elastic cradle: the last grain leaves with the striker's velocity, the rest stand
    assert v[-1, 0] == pytest.approx(20.0, rel=1e-9)
    assert np.all(np.abs(v[:-1, 0]) < 1e-9)
    assert max(rounds) <= 100


def test_dense_cluster_in_a_box(grains):
    rng = np.random.default_rng(3)
    sites = [(1.0 + 0.52 * i, 1.0 + 0.52 * j) for i in range(12) for j in range(12)]
    cluster = [(x, y, *rng.normal(0, 20, 2)) for x, y in sites]
    g = grains(cluster, coeffs="* * 0.5 0.5", box=(0.0, 20.0, 0.0, 20.0))
    energy = g.kinetic()
    for _ in range(100):
        g.run(5)
        _, v = g.state()
        assert np.all(np.isfinite(v))
        assert g.kinetic() <= energy * (1 + 1e-12)
        energy = g.kinetic()
        assert g.max_overlap() <= 0.01 + 1e-9
        assert g.pair(2) <= 100    # rounds: bounded work per step
    assert g.pair(1) > 100    # collisions did happen


def test_overlapping_start_separates_without_explosion(grains):
    # nine grains created 0.3 apart: 40% overlaps (already resolved by the setup's run 0)
    pile = [(10.0 + 0.3 * (k % 3), 10.0 + 0.3 * (k // 3), 0.0, 0.0) for k in range(9)]
    g = grains(pile)
    assert g.max_overlap() <= 0.01 + 1e-9
    g.run(20)
    _, v = g.state()
    assert np.all(v == 0.0)    # pushed apart in position only: no velocity, no energy
    assert g.max_overlap() <= 0.01 + 1e-9


def test_grain_squeezed_between_bed_and_grain(tmp_path):
    lmp = instance()
    lmp.commands_string(script(
        "set atom 2 vy -300", "pair_style bedload/restitution", "pair_coeff * * 0.8 0.8",
        f"fix fluid all bedload/drag {FLUID} weight 980 0 -1 0",
        f"fix bed all bedload/wall regular diameter {D} restitution 0.7 0.4",
        "fix 2d all enforce2d", "timestep 2e-3", "run 0 post no",
        grains=[(5.0, 0.44), (5.0, 1.2)], box=(0, 10, -1, 10), boundary="p f p",
        ghost_velocities=True))
    for _ in range(300):
        lmp.command("run 1 pre no post no")
        x = np.array(lmp.numpy.extract_atom("x")[:2])
        assert np.all(np.isfinite(x))
        # both grains above the bed surface (pocket height 0.866 d at x = 5)
        assert np.all(x[:, 1] >= math.sqrt(0.75) * D - 1e-9)
        assert np.linalg.norm(x[0] - x[1]) >= D * (1 - 0.01) - 1e-9
    lmp.close()


DETERMINISTIC = """pair_style bedload/restitution
pair_coeff * * 0.8 0.8
fix fluid all bedload/drag fluid 1.0 0.01 drag off addedmass 0
fix coll all bedload/collisions events events.txt 10
fix 2d all enforce2d
compute p all pair bedload/restitution
variable px equal mass(all)*vcm(all,x)
variable py equal mass(all)*vcm(all,y)
thermo_style custom step c_p[1] c_p[2] c_p[3] v_px v_py
thermo_modify format float %.17g
thermo 10
timestep 1e-3
run 60
write_dump all custom final.dump id x y vx vy f_coll modify sort id format float %.17g
"""


def write_cluster(path, count=200, seed=5, box=10.0):
    rng = np.random.default_rng(seed)
    side = int(math.ceil(math.sqrt(count)))
    pts = [((i + 0.5) * box / side, (j + 0.5) * box / side) for i in range(side) for j in range(side)]
    pts = np.array(pts[:count]) + rng.uniform(-0.05, 0.05, (count, 2))
    vel = rng.normal(0.0, 15.0, (count, 2))
    write_data(path, "grains", ((0, box), (0, box), (-D / 2, D / 2)), pts, vel)


def run_cluster(tmp_path, name, nprocs=1, sort="1000 0.0", which="lmp_bedload"):
    folder = tmp_path / name
    folder.mkdir()
    write_cluster(folder / "grains.data")
    (folder / "in.cluster").write_text(script(DETERMINISTIC, data="grains.data", sort=sort,
                                              ghost_velocities=True))
    out = runner.run(which, folder / "in.cluster", nprocs=nprocs).stdout
    return folder, out, read_frames(folder / "final.dump")[-1]


def thermo_rows(out):
    return thermo_table(out)[1]


@pytest.mark.mpi
def test_ranks_and_neighbor_order_give_the_same_collisions(tmp_path):
    ref_dir, ref_out, ref = run_cluster(tmp_path, "np1")
    ref_rows = thermo_rows(ref_out)
    assert ref_rows[-1, 2] > 50    # collisions happened
    for name, nprocs, sort in (("np2", 2, "1000 0.0"), ("np4", 4, "1000 0.0"),
                               ("nosort", 1, "0 0.0"), ("sort1", 1, "1 0.0")):
        folder, out, frame = run_cluster(tmp_path, name, nprocs=nprocs, sort=sort)
        rows = thermo_rows(out)
        np.testing.assert_array_equal(rows[:, :3], ref_rows[:, :3])    # same collision counts
        np.testing.assert_allclose(frame.data, ref.data, rtol=1e-9, atol=1e-9)
        assert (folder / "events.txt").read_text().count("\n") == \
            (ref_dir / "events.txt").read_text().count("\n")
    # momentum conserved to round-off, on every rank count
    p = ref_rows[:, 4:6]
    assert np.max(np.abs(p - p[0])) < 1e-12 * np.max(np.abs(p[0])) * 100 + 1e-12


def pair_scene(*body, atom_style="sphere", ghost_velocities=True):
    """Two grains of two types, 1 cm apart, then `body` (an atomic style: unit masses)."""
    return script(*body, grains=[(5, 5), (6, 5)], grain_types=[1, 2], types=2,
                  atom_style=atom_style, ghost_velocities=ghost_velocities, atom_map=False,
                  material=True if atom_style == "sphere" else "mass * 1.0")


PAIR_BAD = [
    ("e-above-1", "pair_style bedload/restitution\npair_coeff * * 1.2 0.8",
     "e_p (tangential restitution) must be a number from 0 to 1, got '1.2'"),
    ("f-below-0", "pair_style bedload/restitution\npair_coeff * * 0.8 -0.1",
     "f_p (normal restitution) must be a number from 0 to 1"),
    ("coeff-count", "pair_style bedload/restitution\npair_coeff * * 0.8", "needs I J e_p f_p"),
    ("missing-coeffs", "pair_style bedload/restitution\npair_coeff 1 1 0.8 0.8\nrun 0",
     "All pair coeffs are not set"),
    ("rounds", "pair_style bedload/restitution rounds 0",
     "keyword 'rounds' must be an integer from 1 to 1000000000, got '0'"),
    ("tolerance", "pair_style bedload/restitution tolerance 0.7",
     "keyword 'tolerance' (a fraction of r_i + r_j) must be a number >= 0 and < 0.5, got '0.7'"),
    ("unknown", "pair_style bedload/restitution speed 3", "unknown keyword 'speed'"),
    ("collisions-without-pair", "pair_style zero 1.0\npair_coeff * *\n"
     "fix c all bedload/collisions\nrun 0", "needs pair_style bedload/restitution"),
    ("collisions-histogram", "fix c all bedload/collisions histogram 10 5 1",
     "needs yhi > ylo"),
]


@pytest.mark.parametrize("case", PAIR_BAD, ids=[c[0] for c in PAIR_BAD])
def test_pair_bad_input_is_a_clear_error(tmp_path, lammps_runner, case):
    _, body, fragment = case
    path = tmp_path / "in.bad"
    path.write_text(pair_scene(body, "run 0"))
    expect_lammps_error(lammps_runner, path, fragment)


def test_pair_needs_ghost_velocities_and_sphere_atoms(tmp_path, lammps_runner):
    path = tmp_path / "in.bad"
    path.write_text(pair_scene("pair_style bedload/restitution", "pair_coeff * * 0.8 0.8",
                               "run 0", ghost_velocities=False))
    expect_lammps_error(lammps_runner, path, "requires ghost velocities")
    path.write_text(pair_scene("pair_style bedload/restitution", "pair_coeff * * 0.8 0.8",
                               "run 0", atom_style="atomic"))
    expect_lammps_error(lammps_runner, path, "requires per-atom radius and mass")


def test_coefficients_survive_restart_and_data_file(tmp_path):
    first = tmp_path / "in.first"
    first.write_text(pair_scene("pair_style bedload/restitution rounds 7 tolerance 0.02\n"
                                "pair_coeff 1 1 0.8 0.6\npair_coeff 2 2 0.5 0.9\n"
                                "pair_coeff 1 2 0.3 0.4\nrun 0\nwrite_restart pair.restart\n"
                                "write_data pair.data pair ij"))
    runner.run("lmp_bedload", first)
    second = tmp_path / "in.second"
    second.write_text("read_restart pair.restart\ncomm_modify vel yes\nrun 0\n"
                      "write_data again.data pair ij\n")
    runner.run("lmp_bedload", second)
    for name in ("pair.data", "again.data"):
        text = (tmp_path / name).read_text()
        assert "1 1 0.8 0.6" in text and "2 2 0.5 0.9" in text and "1 2 0.3 0.4" in text


def test_frozen_grains_have_infinite_mass(tmp_path):
    path = tmp_path / "in.frozen"
    path.write_text((runner.REPO / "examples" / "pair" / "in.compare").read_text()
                    .split("# ---------------- Part B")[0]
                    .replace("../../potentials", str(runner.REPO / "potentials")))
    out = runner.run("lmp_bedload", path).stdout
    line = [s for s in out.splitlines() if s.startswith("BEDLOAD compare")][0]
    assert "grain-grain 0.8000" in line and "grain-bed 0.4000" in line


@pytest.mark.parametrize("model", ["restitution", "granular"])
def test_compare_example_runs_both_models(lammps_runner, model, tmp_path):
    if lammps_runner == "lmp_bedload" or model == "restitution":
        compare = example_copy(tmp_path, "pair", "in.compare")
        out = runner.run(lammps_runner, compare, variables={"model": model}).stdout
        lines = [s for s in out.splitlines() if s.startswith("BEDLOAD compare")]
        assert len(lines) == (3 if model == "restitution" else 2)
        if model == "restitution":
            assert "grain-grain 0.8000" in lines[0] and "grain-bed 0.4000" in lines[0]
            assert int(lines[2].split(":")[1].split()[0]) > 100    # collisions recorded


def test_collision_statistics_counts_and_height_pdf(grains):
    rng = np.random.default_rng(9)
    sites = [(1.0 + 0.8 * i, 1.0 + 0.8 * j) for i in range(10) for j in range(10)]
    g = grains([(x, y, *rng.normal(0, 30, 2)) for x, y in sites], coeffs="* * 0.9 0.9")
    g.run(300)
    collisions = g.pair(1)
    counts = sorted_by_id(g.lmp, g.lmp.numpy.extract_fix("coll", 1, 1))
    assert collisions > 50
    # every collision counts once for each of its two grains
    assert np.sum(counts) == 2 * collisions
    recorded = g.lmp.extract_fix("coll", 0, 0)
    assert recorded == collisions
    table = np.array([[g.lmp.extract_fix("coll", 0, 2, r, c) for c in range(2)]
                      for r in range(50)])
    width = table[1, 0] - table[0, 0]
    assert np.sum(table[:, 1]) * width == pytest.approx(1.0, abs=1e-12)
    assert len(g.events()) == collisions


def test_three_dimensional_oblique_collision():
    """3d: the vector form holds with out-of-plane components; momentum and the
    restitution ratios along and across the normal."""
    lmp = instance()
    lmp.commands_string(script(
        "pair_style bedload/restitution", "pair_coeff * * 0.6 0.7",
        f"fix fluid all bedload/drag {FLUID} drag off addedmass 0", "timestep 1e-3",
        "run 0 post no", grains=[(5.0, 10.0, 10.0, 12, 1, -0.5), (8.0, 10.2, 10.15, -8, -1, 0.5)],
        box=(0, 20, 0, 20, 0, 20), dimension=3, ghost_velocities=True))
    x0 = np.array(lmp.numpy.extract_atom("x")[:2])
    v0 = np.array(lmp.numpy.extract_atom("v")[:2])
    lmp.command("run 300 post no")
    v = np.array(lmp.numpy.extract_atom("v")[:2])
    w0, w1 = v0[0] - v0[1], v[0] - v[1]
    # contact: first t with |r0 + w0 t| = d
    r0 = x0[0] - x0[1]
    a, b, c = w0 @ w0, r0 @ w0, r0 @ r0 - D * D
    t = (-b - math.sqrt(b * b - a * c)) / a
    n = (r0 + w0 * t) / D
    assert w1 @ n == pytest.approx(-0.7 * (w0 @ n), rel=1e-10)
    np.testing.assert_allclose(w1 - (w1 @ n) * n, 0.6 * (w0 - (w0 @ n) * n), rtol=1e-10,
                               atol=1e-10)
    np.testing.assert_allclose(v.sum(axis=0), v0.sum(axis=0), rtol=1e-13, atol=1e-12)
    lmp.close()
