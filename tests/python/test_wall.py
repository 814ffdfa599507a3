"""fix bedload/wall through real LAMMPS: rebound against Eq. 3, back-interpolated contacts,
rest and rolling, tunnelling, hop statistics against a hand computation, the random bed,
MPI ranks, restart, bad input and the example."""

import math
import os

import numpy as np
import pytest

from bedload import runner
from bedload.physics import BedPlane, BedRow
from bedload.readers import read_bedfile, read_frames, read_wall_events
from conftest import closing_factory, example_copy, expect_lammps_error
from scenes import D, G, NU, RHO, SIGMA_REL, LammpsScene, instance, script, sorted_by_id

# submerged weight over inertial mass (cm/s^2), with fix bedload/drag's added mass C_M = 0.5
G_EFF = G * (SIGMA_REL - 1.0) / (SIGMA_REL + 0.5)

RTOL_EXACT = 1e-12      # straight-line motion: contacts and rebounds are exact
RTOL_HOPS = 1e-4        # hop statistics under gravity against the closed form at dt = 1e-4 s


class Bed(LammpsScene):
    """In-process LAMMPS: grains over a bed, fix bedload/drag + fix bedload/wall."""

    def __init__(self, tmp_path, wall, grains, drag="weight 980 0 -1 0", dt=1e-3,
                 length=10.0, height=20.0, events=True):
        self.events_path = tmp_path / "events.txt"
        super().__init__(script(
            f"fix fluid all bedload/drag fluid {RHO} {NU} {drag}",
            f"fix bed all bedload/wall {wall}"
            + (f" events {self.events_path} 1" if events else ""),
            "fix 2d all enforce2d", f"timestep {dt}", "run 0 post no",
            grains=grains, box=(0, length, -1, height), boundary="p f p"))

    def vector(self, index):
        return self.lmp.extract_fix("bed", 0, 1, index)

    def peratom(self):
        return sorted_by_id(self.lmp, self.lmp.numpy.extract_fix("bed", 1, 2))

    def events(self):
        self.lmp.command("run 0 post no")    # post_run flushes the buffer
        return read_wall_events(self.events_path)

@pytest.fixture
def bed(tmp_path):
    yield from closing_factory(lambda *args, **kwargs: Bed(tmp_path, *args, **kwargs))


def free(e, f, style="flat"):
    """A wall with no rest threshold, for tests of single rebounds without gravity."""
    return f"{style} diameter {D} restitution {e} {f} rest 0" if style != "flat" else \
        f"flat plane 0.0 restitution {e} {f} rest 0"


@pytest.mark.parametrize("e,f", [(0.7, 0.4), (0.55, 0.4), (1.0, 1.0), (0.0, 0.0)])
def test_flat_bed_rebound_is_exactly_eu_minus_fv(bed, e, f):
    b = bed(free(e, f), [(2.0, 1.0, 40.0, -30.0)], drag="drag off", dt=1e-3)
    b.run(200)
    _, v = b.state()
    contacts, hops = b.events()
    assert len(contacts["time"]) == 1
    assert contacts["u_out"][0] == pytest.approx(e * 40.0, rel=RTOL_EXACT, abs=1e-12)
    assert contacts["v_out"][0] == pytest.approx(f * 30.0, rel=RTOL_EXACT, abs=1e-12)
    assert v[0, 0] == pytest.approx(e * 40.0, rel=RTOL_EXACT, abs=1e-12)
    assert v[0, 1] == pytest.approx(f * 30.0, rel=RTOL_EXACT, abs=1e-12)


def rebound_matrix(alpha, e, f):
    c, s = math.cos(alpha), math.sin(alpha)
    return np.array([[e * c * c - f * s * s, (e + f) * c * s],
                     [(e + f) * c * s, e * s * s - f * c * c]])


@pytest.mark.parametrize("offset", [-0.2, -0.1, -0.03, 0.0, 0.05, 0.12, 0.2])
def test_contact_at_known_angle_rebounds_as_matrix_of_eq3(bed, offset):
    """A grain falls straight onto the bed grain at x = 2.25 with a horizontal offset:
    the contact normal is known, so the rebound must be Xi_0(alpha) v_in."""
    centre = float(BedRow.regular(10.0, D).centre(4)[0])    # bed grain centres d/2 + k d
    v_in = np.array([0.0, -50.0])
    b = bed(free(0.7, 0.4, "regular"), [(centre + offset, 3.0, *v_in)], drag="drag off")
    b.run(150)
    contacts, _ = b.events()
    assert len(contacts["time"]) == 1
    n = np.array([offset, math.sqrt(D * D - offset * offset)]) / D
    alpha = math.atan2(-n[0], n[1])
    expected = rebound_matrix(alpha, 0.7, 0.4) @ v_in
    assert contacts["alpha"][0] == pytest.approx(math.degrees(alpha), abs=1e-6)
    np.testing.assert_allclose([contacts["u_out"][0], contacts["v_out"][0]], expected,
                               rtol=1e-10, atol=1e-10)


def test_contact_point_and_time_equal_linear_motion(bed):
    x0, y0, u, v = 1.3, 2.0, 20.0, -40.0
    b = bed(free(0.7, 0.4, "regular"), [(x0, y0, u, v)], drag="drag off", dt=7e-4)
    b.run(100)
    contacts, _ = b.events()
    t, xc, yc = contacts["time"][0], contacts["x"][0], contacts["y"][0]
    # exact: first t with |(x0 + u t, y0 + v t) - c_k| = d over the bed grains
    best = None
    row = BedRow.regular(10.0, D)
    for k in range(20):
        c = np.array(row.centre(k), dtype=float)
        p0, w = np.array([x0, y0]) - c, np.array([u, v])
        a, bb, cc = w @ w, p0 @ w, p0 @ p0 - D * D
        disc = bb * bb - a * cc
        if disc > 0 and bb < 0:
            root = (-bb - math.sqrt(disc)) / a
            best = root if best is None else min(best, root)
    assert t == pytest.approx(best, rel=RTOL_EXACT)
    assert xc == pytest.approx(x0 + u * best, rel=RTOL_EXACT)
    assert yc == pytest.approx(y0 + v * best, rel=RTOL_EXACT)


def test_kinetic_energy_never_increases_at_contacts(bed):
    b = bed(f"regular diameter {D} restitution 0.7 0.4",
            [(1.0 + 0.9 * i, 1.0 + 0.3 * i) for i in range(10)],
            drag="weight 980 0 -1 0 flow log 13.6 0.4 0.5 0.0", dt=5e-4, length=20.0)
    b.run(4000)
    contacts, _ = b.events()
    assert len(contacts["time"]) > 200
    e_in = contacts["u_in"] ** 2 + contacts["v_in"] ** 2
    e_out = contacts["u_out"] ** 2 + contacts["v_out"] ** 2
    assert np.all(e_out <= e_in * (1 + 1e-12))


def surface_height(x, style):
    """Centre height of a grain of diameter D resting on the bed of the 10 cm box at x."""
    bed = BedPlane() if style == "flat" else BedRow.regular(10.0, D)
    return bed.surface(x, D / 2)


@pytest.mark.parametrize("style", ["flat", "regular"])
def test_dropped_grain_comes_to_rest_and_stays(bed, style):
    wall = f"{style} diameter {D} restitution 0.7 0.4" if style != "flat" else \
        "flat plane 0.0 restitution 0.7 0.4"
    b = bed(wall, [(5.1, 3.0)], dt=1e-3)
    ys = []
    for _ in range(60):
        b.run(10)
        x, v = b.state()
        ys.append((x[0, 0], x[0, 1], v[0, 0], v[0, 1]))
    ys = np.array(ys)
    assert np.all(np.isfinite(ys))
    assert np.all(ys[:, 1] >= surface_height(ys[:, 0], style) - 1e-12)
    rest_x, rest_y = ys[-1, 0], ys[-1, 1]
    # at rest: no velocity, on the bed, and it stays put
    assert b.peratom()[0, 0] == 2    # state: resting
    assert abs(ys[-1, 2]) == 0.0 and abs(ys[-1, 3]) == 0.0
    b.run(2000)
    x, v = b.state()
    assert x[0, 0] == pytest.approx(rest_x, abs=1e-12) and x[0, 1] == pytest.approx(rest_y, abs=1e-12)
    assert np.all(v == 0.0)
    # bounded: a handful of bounces, not infinitely many
    assert b.vector(0) < 30
    # where bedload.physics puts a grain touching the bed
    assert rest_y == pytest.approx(float(surface_height(np.array([rest_x]), style)[0]), rel=1e-9)
    if style == "regular":    # in the pocket between two bed grains
        assert rest_y == pytest.approx(math.sqrt(0.75) * D, rel=1e-9)
        origin = BedRow.regular(10.0, D).origin    # bed grain k at origin + k d
        assert (rest_x - origin) / D % 1.0 == pytest.approx(0.5, abs=1e-9)


@pytest.mark.parametrize("ustar,regime", [(4.0, "rest"), (5.0, "rolls"), (9.4, "saltates")])
def test_weak_flow_rolls_strong_flow_saltates(bed, ustar, regime):
    b = bed(f"regular diameter {D} restitution 0.7 0.4", [(5.0, 0.44)],
            drag=f"weight 980 0 -1 0 flow log {ustar} 0.4 0.5 0.0", dt=5e-4, events=False)
    heights, xs = [], []
    for _ in range(100):
        b.run(100)
        x, _ = b.state()
        heights.append(x[0, 1])
    ix = b.lmp.numpy.extract_atom("image")[0]
    x, _ = b.state()
    travelled = x[0, 0] + ((int(ix) & 1023) - 512) * 10.0 - 5.0
    highest = max(heights) / D
    if regime == "rest":
        assert abs(travelled) < D and highest < 0.9
    elif regime == "rolls":
        assert travelled > 10 * D and highest < 1.3    # near the bed, never a real hop
    else:
        assert travelled > 50 * D and b.vector(9) / D > 1.0 and b.vector(8) / D > 2.0


def test_fast_grain_never_ends_below_the_bed(bed):
    """500 cm/s at dt = 5e-3 s: 5 bed spacings per step, shot into the bed."""
    b = bed(f"regular diameter {D} restitution 0.7 0.4", [(1.0, 1.5, 500.0, -300.0)],
            drag="drag off weight 980 0 -1 0", dt=5e-3, events=False, height=100.0)
    for _ in range(200):
        b.run(1)
        x, v = b.state()
        assert np.all(np.isfinite(x)) and np.all(np.isfinite(v))
        assert x[0, 1] >= surface_height(x[:1, 0] % 10.0, "regular")[0] - 1e-12
    assert b.vector(0) >= 1


def hop_closed_form(h0, u0, e, f, count):
    """Flat bed, gravity only: launch speeds f^k v_1; durations, lengths, heights."""
    v_launch = f * math.sqrt(2 * G_EFF * (h0 - D / 2))
    hops = []
    u = u0
    for _ in range(count):
        u = e * u
        duration = 2 * v_launch / G_EFF
        hops.append((u * duration, D / 2 + v_launch ** 2 / (2 * G_EFF), duration))
        v_launch *= f
    return np.array(hops)


def test_hop_statistics_equal_hand_computation(bed):
    e, f, h0, u0 = 0.9, 0.8, 2.0, 10.0
    b = bed(f"flat plane 0.0 restitution {e} {f} rest 0", [(1.0, h0, u0, 0.0)],
            drag="drag off weight 980 0 -1 0", dt=1e-4, length=200.0)
    b.run(6000)
    contacts, hops = b.events()
    expected = hop_closed_form(h0, u0, e, f, 4)
    assert len(hops["length"]) >= 4 and len(contacts["time"]) == len(hops["length"]) + 1
    np.testing.assert_allclose(hops["length"][:4], expected[:, 0], rtol=RTOL_HOPS)
    np.testing.assert_allclose(hops["height"][:4], expected[:, 1], rtol=RTOL_HOPS)
    np.testing.assert_allclose(hops["duration"][:4], expected[:, 2], rtol=RTOL_HOPS)
    # the global vector holds the same counts and means
    assert b.vector(0) == len(contacts["time"]) and b.vector(1) == len(hops["length"])
    assert b.vector(8) == pytest.approx(hops["length"].mean(), rel=1e-9)
    assert b.vector(9) == pytest.approx(hops["height"].mean(), rel=1e-9)
    assert b.vector(2) == pytest.approx(contacts["u_in"].mean(), rel=1e-9)


def test_histograms_are_normalised_densities(bed):
    b = bed(f"regular diameter {D} restitution 0.7 0.4 histogram 40 300 30 4",
            [(1.0 + 0.9 * i, 1.0) for i in range(10)],
            drag="weight 980 0 -1 0 flow log 13.6 0.4 0.5 0.0", dt=5e-4, length=20.0)
    b.run(4000)
    table = np.array([[b.lmp.extract_fix("bed", 0, 2, r, c) for c in range(16)]
                      for r in range(40)])
    for q in range(8):
        centres, pdf = table[:, 2 * q], table[:, 2 * q + 1]
        width = centres[1] - centres[0]
        assert np.sum(pdf) * width == pytest.approx(1.0, abs=1e-9), q


# ---------------------------------------------------------------------------
# Scripts through the runners: random bed, MPI ranks, restart, bad input, example

RANDOM = script(f"fix bed all bedload/wall random 4242 diameter {D} restitution 0.55 0.4 rest 0.1 "
                "bedfile bed.txt", "run 0", box=(0, 1000, -2, 5), boundary="p f p",
                atom_map=False, material=False)


@pytest.mark.mpi
def test_random_bed_reproducible_identical_across_ranks_with_sigma_d_over_3(tmp_path):
    heights = []
    for name, nprocs in (("a", 1), ("b", 1), ("c", 2)):
        folder = tmp_path / name
        folder.mkdir()
        (folder / "in.bed").write_text(RANDOM)
        runner.run("lmp_bedload", folder / "in.bed", nprocs=nprocs)
        heights.append(np.loadtxt(folder / "bed.txt")[:, 2])
    assert np.array_equal(heights[0], heights[1]) and np.array_equal(heights[0], heights[2])
    n = len(heights[0])
    assert n == 2000
    sigma = D / 3
    assert abs(heights[0].mean()) < 4 * sigma / math.sqrt(n)
    assert abs(heights[0].std(ddof=1) - sigma) < 4 * sigma / math.sqrt(2 * n)
    other = tmp_path / "other"
    other.mkdir()
    (other / "in.bed").write_text(RANDOM.replace("random 4242", "random 4243"))
    runner.run("lmp_bedload", other / "in.bed")
    assert not np.array_equal(np.loadtxt(other / "bed.txt")[:, 2], heights[0])


def test_the_python_regular_bed_is_the_bed_of_the_fix(tmp_path):
    """bedload.physics's regular row, made in Python alone, against the bed grain centres
    fix bedload/wall writes (bedfile)."""
    folder = tmp_path / "regular"
    folder.mkdir()
    (folder / "in.bed").write_text(RANDOM.replace("random 4242", "regular"))
    runner.run("lmp_bedload", folder / "in.bed")
    index, x_written, y_written, diameter = read_bedfile(folder / "bed.txt")
    row = BedRow.regular(1000, D)
    assert row.count == len(index) == 2000 and diameter == D
    x, y = row.centre(index)
    np.testing.assert_array_equal(x, x_written)
    np.testing.assert_array_equal(y, y_written)


def test_the_python_random_bed_surface_is_where_the_fix_finds_contacts(bed, tmp_path):
    """The random row of bedload.physics, from the heights the fix writes, against the
    fix's own contact detection: grains falling straight down without drag touch the bed
    where BedRow.surface says (contact centres are exact for straight-line motion), and
    its centres x are those the fix writes."""
    bedfile = tmp_path / "bed.txt"
    xs = [0.13 + 0.47 * i for i in range(21)]
    b = bed(f"random 4242 diameter {D} restitution 0.7 0.4 rest 0 bedfile {bedfile}",
            [(x, 2.0, 0.0, -40.0) for x in xs], drag="drag off", dt=7e-4)
    b.run(100)
    contacts, _ = b.events()
    index, x_written, heights, _ = read_bedfile(bedfile)
    row = BedRow(D, heights)
    np.testing.assert_array_equal(row.centre(index)[0], x_written)
    first = {}
    for k in np.argsort(contacts["time"], kind="stable"):
        first.setdefault(int(contacts["id"][k]), k)
    assert len(first) == len(xs)
    for atom, k in first.items():
        x = xs[atom - 1]
        assert contacts["x"][k] == pytest.approx(x, rel=RTOL_EXACT)
        assert contacts["y"][k] == pytest.approx(float(row.surface(x, D / 2)), rel=RTOL_EXACT)
    assert np.ptp([contacts["y"][k] for k in first.values()]) > 0.1 * D    # a rough bed


MANY = script("""\
fix fluid all bedload/drag fluid 1.0 0.01 weight 980 0 -1 0 flow log 13.6 0.4 0.5 0.0
fix bed all bedload/wall random 77 diameter 0.5 restitution 0.55 0.4 events events.txt 500
fix 2d all enforce2d
timestep 5e-4
thermo 500
thermo_style custom step f_bed[1] f_bed[2] f_bed[9] f_bed[10] f_bed[12]
run ${nsteps}
write_dump all custom final.dump id x y vx vy ix f_bed[1] f_bed[2] f_bed[3] &
    modify sort id format float %.17g
""", grains=[("0.3", "1.0")] + [(f"{0.4 + 0.5 * i:.2f}", f"{1.0 + 0.13 * (i % 7):.2f}")
                                for i in range(1, 39)],
    box=(0, 20, -1, 10), boundary="p f p", comm_cutoff=1.0, prelude="variable nsteps index 2000")


def run_many(tmp_path, name, nprocs=1, text=MANY, which="lmp_bedload"):
    folder = tmp_path / name
    folder.mkdir()
    (folder / "in.many").write_text(text)
    runner.run(which, folder / "in.many", nprocs=nprocs)
    return folder


@pytest.mark.mpi
def test_one_and_two_ranks_give_the_same_events(tmp_path):
    one = run_many(tmp_path, "np1")
    two = run_many(tmp_path, "np2", nprocs=2)
    events_one = (one / "events.txt").read_text()
    assert events_one == (two / "events.txt").read_text()
    contacts, hops = read_wall_events(one / "events.txt")
    assert len(contacts["time"]) > 300 and len(hops["time"]) > 250
    a, b = read_frames(one / "final.dump")[-1], read_frames(two / "final.dump")[-1]
    np.testing.assert_array_equal(a.data, b.data)


RESTART_FIRST = MANY.replace("run ${nsteps}", "run 1000\nwrite_restart half.restart\nrun 1000")
RESTART_SECOND = """units cgs
read_restart half.restart
neigh_modify delay 0 every 1 check yes
comm_modify cutoff 1.0
fix fluid all bedload/drag fluid 1.0 0.01 weight 980 0 -1 0 flow log 13.6 0.4 0.5 0.0
fix bed all bedload/wall random 77 diameter 0.5 restitution 0.55 0.4
fix 2d all enforce2d
timestep 5e-4
thermo_style custom step f_bed[1] f_bed[2] f_bed[9] f_bed[10] f_bed[12]
run 1000
print "TOTALS $(f_bed[1]:%.0f) $(f_bed[2]:%.0f) $(f_bed[9]:%.15g)"
write_dump all custom final.dump id x y vx vy ix f_bed[1] f_bed[2] f_bed[3] &
    modify sort id format float %.17g
"""


def test_restart_keeps_hop_state_and_statistics(tmp_path):
    whole = run_many(tmp_path, "whole", text=MANY.replace(
        "write_dump", 'print "TOTALS $(f_bed[1]:%.0f) $(f_bed[2]:%.0f) $(f_bed[9]:%.15g)"\n'
        "write_dump"))
    folder = run_many(tmp_path, "parts", text=RESTART_FIRST)
    (folder / "final.dump").unlink()
    (folder / "in.second").write_text(RESTART_SECOND)
    second = runner.run("lmp_bedload", folder / "in.second")
    np.testing.assert_array_equal(read_frames(whole / "final.dump")[-1].data,
                                  read_frames(folder / "final.dump")[-1].data)
    whole_out = runner.run("lmp_bedload", whole / "in.many").stdout
    totals = [line for line in whole_out.splitlines() if line.startswith("TOTALS")]
    assert totals and totals == [line for line in second.stdout.splitlines()
                                 if line.startswith("TOTALS")]


def wall_scene(*body, dimension=2):
    """One grain in a 10 cm box over the bed, then `body`; 3d: the box 10 cm deep."""
    if dimension == 3:
        return script(*body, grains=[(5, 5, 0)], box=(0, 10, -1, 10, 0, 10), dimension=3,
                      boundary="p f p", atom_map=False)
    return script(*body, grains=[(5, 5)], box=(0, 10, -1, 10), boundary="p f p",
                  atom_map=False)


W = "fix bed all bedload/wall"
RW = "restitution 0.7 0.4 rest 0.1"
WALL_BAD = [
    ("no-style", f"{W}", "needs a bed style"),
    ("unknown-style", f"{W} wavy {RW}", "unknown bed style 'wavy'"),
    ("random-no-seed", f"{W} random", "needs a seed"),
    ("random-bad-seed", f"{W} random -3 diameter 0.5 {RW}", "random seed must be an integer from 1 to 2147483647, got '-3'"),
    ("e-above-1", f"{W} flat restitution 1.3 0.4", "restitution e (tangential) must be a number from 0 to 1, got '1.3'"),
    ("f-below-0", f"{W} flat restitution 0.7 -0.1", "restitution f (normal) must be a number from 0 to 1"),
    ("no-restitution", f"{W} flat rest 0.1", "give the restitution coefficients"),
    ("restitution-missing", f"{W} flat restitution 0.7", "needs 2 value(s)"),
    ("diameter-zero", f"{W} regular diameter 0 {RW}", "diameter d_b must be a finite number > 0, got '0'"),
    ("regular-no-diameter", f"{W} regular {RW}", "needs keyword 'diameter d_b'"),
    ("bed-above-box", f"{W} flat plane 12 {RW}", "is not below the top of the box"),
    ("bed-below-box", f"{W} flat plane -3 {RW}", "is below the bottom of the box"),
    ("not-whole-spacings", f"{W} regular diameter 0.3 {RW}", "whole number of bed grain diameters"),
    ("sigma-not-random", f"{W} regular diameter 0.5 sigma 0.1 {RW}", "applies to bed style random only"),
    ("sigma-negative", f"{W} random 5 diameter 0.5 sigma -1 {RW}", "sigma must be a finite number >= 0, got '-1'"),
    ("rest-negative", f"{W} flat restitution 0.7 0.4 rest -1", "rest (auto or a normal speed v_rest) must be a finite number >= 0"),
    ("rest-auto-no-weight", f"{W} flat restitution 0.7 0.4\nrun 0", "'rest auto' needs a fix bedload/drag with weight on"),
    ("maxcontacts", f"{W} flat {RW} maxcontacts 0", "maxcontacts must be an integer from 1 to 1000000, got '0'"),
    ("histogram-bins", f"{W} flat {RW} histogram 0 1 1 1", "histogram nbins must be an integer from 1 to 10000000, got '0'"),
    ("histogram-range", f"{W} flat {RW} histogram 10 -1 1 1", "histogram vmax must be a number from 1e-100 to 1e+100, got '-1'"),
    ("events-every", f"{W} flat {RW} events ev.txt 0", "events every must be an integer from 1 to 2147483647, got '0'"),
    ("coeffs-missing-name", f"{W} flat coeffs {runner.REPO}/potentials/bedload_wall.coeffs wavy",
     "no coefficient set 'wavy'"),
    ("unknown-keyword", f"{W} flat {RW} friction 0.3", "unknown keyword 'friction'"),
]


@pytest.mark.parametrize("case", WALL_BAD, ids=[c[0] for c in WALL_BAD])
def test_wall_bad_input_is_a_clear_error(tmp_path, lammps_runner, case):
    _, body, fragment = case
    path = tmp_path / "in.bad"
    path.write_text(wall_scene(body, "run 0"))
    expect_lammps_error(lammps_runner, path, fragment)


def test_wall_2d_only_bed_in_3d_is_an_error(tmp_path, lammps_runner):
    path = tmp_path / "in.bad"
    path.write_text(wall_scene(f"{W} regular diameter 0.5 {RW}", "run 0", dimension=3))
    expect_lammps_error(lammps_runner, path, "is 2d only")


def test_flat_bed_works_in_3d(bed, tmp_path):
    lmp = instance()
    lmp.commands_string(script(
        "velocity all set 10 0 5", f"fix fluid all bedload/drag fluid {RHO} {NU} weight 980 0 -1 0",
        "fix bed all bedload/wall flat plane 0.0 restitution 0.7 0.4", "timestep 1e-3",
        "run 3000 post no", grains=[(5, 3, 5)], box=(0, 10, -1, 10, 0, 10), dimension=3,
        boundary="p f p", atom_map=False))
    x = np.array(lmp.numpy.extract_atom("x")[:1])
    assert x[0, 1] == pytest.approx(0.25, abs=1e-12)
    lmp.close()


def test_wall_example_through_every_runner(lammps_runner, tmp_path):
    example = example_copy(tmp_path, "wall", "in.wall")
    proc = runner.run(lammps_runner, example, variables={"t_end": 5.0})
    lines = [line for line in proc.stdout.splitlines() if line.startswith("BEDLOAD wall")]
    assert len(lines) == 4 and "hops" in lines[0]
    if lammps_runner != "lmp_bedload":
        reference = runner.run("lmp_bedload", example, variables={"t_end": 5.0}).stdout
        assert lines == [line for line in reference.splitlines()
                         if line.startswith("BEDLOAD wall")]
