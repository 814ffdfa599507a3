"""Friction and rotation through real LAMMPS (issue 24): pair bedload/restitution with the
walton law, the bed's contacts through fix bedload/wall's geometry query in the same solve,
spins integrated by fix bedload/drag in Moreau-Jean's order. Each check against its closed
form (doc/pair_bedload_restitution.rst, "Friction and rotation"), tolerances as data."""

import math
import re

import numpy as np
import pytest

from bedload import runner
from conftest import assert_clear_lammps_error, example_copy, thermo_table

G = 981.0                  # cm/s^2
SIGMA = 2.65               # grain density (g/cm^3)
RHO_DRY = 1e-9             # fluid density: the fluid's forces off (g' = g to 4e-10)
D = 0.5                    # grain diameter (cm)
G_EFF = G * (SIGMA - RHO_DRY) / SIGMA

SLOPE_RTOL = 1e-6          # the velocity's slope against its closed form
ROLL_RTOL = 1e-6           # the velocity at the turn to rolling
CREEP_FRACTION = 1e-6      # displacement over 10^4 steps, as a fraction of d
IMPACT_ATOL = 1e-12        # Walton's law for a binary impact (relative to the speeds)


def run_script(tmp_path, text, nprocs=1, name="in.scene"):
    path = tmp_path / name
    path.write_text(text)
    return runner.run("lmp_bedload", path, nprocs=nprocs, timeout=600)


def header(dimension=3, boundary="p f p", box="0 10 0 10 -5 5", types=1):
    return f"""units cgs
dimension {dimension}
boundary {boundary}
atom_style sphere
atom_modify map array
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
region box block {box}
create_box {types} box
"""


def incline_scene(mu, theta_deg, v0=0.0, steps=1000, dt=1e-4):
    theta = math.radians(theta_deg)
    return header() + f"""create_atoms 1 single 5 {D / 2} 0
set type 1 diameter {D}
set type 1 density {SIGMA}
set atom 1 vx {v0}
pair_style bedload/restitution
pair_coeff * * walton 0.5 {mu} 0.0
fix drag all bedload/drag fluid {RHO_DRY} 0.01 drag off addedmass 0 weight {G} {math.sin(theta)!r} {-math.cos(theta)!r} 0
fix bed all bedload/wall flat plane 0 contact walton 0.5 {mu} 0.0
timestep {dt}
variable vx equal vx[1]
variable y equal y[1]
compute om all property/atom omegaz
compute omz all reduce sum c_om
thermo_style custom step time v_vx c_omz v_y
thermo_modify format float %.17g
thermo 1
run {steps}
"""


def incline_acceleration(mu, theta_deg):
    """(rolls, acceleration): a sphere on an incline rolls at (5/7) g' sin(theta) while
    tan(theta) <= (7/2) mu, and slides at g' (sin - mu cos) above."""
    theta = math.radians(theta_deg)
    rolls = math.tan(theta) <= 3.5 * mu
    return rolls, (5.0 / 7.0 * G_EFF * math.sin(theta) if rolls
                   else G_EFF * (math.sin(theta) - mu * math.cos(theta)))


@pytest.mark.parametrize("mu, theta_deg", [(0.4, 15.0), (0.1, 15.0), (0.0, 15.0), (0.4, 50.0)])
def test_incline_rolls_or_slides(tmp_path, mu, theta_deg):
    """Rolling at (5/7) g sin(theta) while tan(theta) <= (7/2) mu, sliding at
    g (sin - mu cos) above, g sin without friction and without spin; on the bed all along."""
    out = run_script(tmp_path, incline_scene(mu, theta_deg)).stdout
    names, rows = thermo_table(out)
    t, vx, omz, y = (rows[:, names.index(c)] for c in ("Time", "v_vx", "c_omz", "v_y"))
    slope = np.polyfit(t[1:], vx[1:], 1)[0]
    rolls, expected = incline_acceleration(mu, theta_deg)
    assert slope == pytest.approx(expected, rel=SLOPE_RTOL)
    np.testing.assert_allclose(y, D / 2, rtol=0, atol=1e-12)
    if mu == 0.0:
        assert np.all(omz == 0.0)
    if rolls:    # no slip at the contact point: v = -omega_z r
        np.testing.assert_allclose(vx[1:] + omz[1:] * D / 2, 0.0, atol=1e-9 * vx[-1])


def side_wall_scene(mu, theta_deg, side, steps=1000, dt=1e-4):
    """A grain against a side wall of fix bedload/wall (keyword sides), gravity tilted into
    that wall by 90 - theta degrees: the wall is an incline, the bed far below."""
    theta = math.radians(theta_deg)
    lo, hi = -4.0, 4.0
    z0, gz = (lo + D / 2, -math.cos(theta)) if side == "lo" else (hi - D / 2, math.cos(theta))
    return header(box="0 10 -60 10 -5 5") + f"""create_atoms 1 single 5 5 {z0!r}
set type 1 diameter {D}
set type 1 density {SIGMA}
pair_style bedload/restitution
pair_coeff * * walton 0.5 0.9 0.0
fix drag all bedload/drag fluid {RHO_DRY} 0.01 drag off addedmass 0 weight {G} {math.sin(theta)!r} 0 {gz!r}
fix bed all bedload/wall flat plane -50 contact walton 0.5 0.9 0.0 sides {lo} {hi} walton 0.5 {mu} 0.0
timestep {dt}
variable vx equal vx[1]
variable z equal z[1]
thermo_style custom step time v_vx v_z
thermo_modify format float %.17g
thermo 1
run {steps}
"""


@pytest.mark.parametrize("mu, theta_deg, side", [(0.4, 15.0, "lo"), (0.4, 60.0, "lo"),
                                                 (0.1, 15.0, "hi")])
def test_side_walls_are_inclines(tmp_path, mu, theta_deg, side):
    """A side wall's own walton law: the grain rolls down it at (5/7) g' sin(theta) while
    tan(theta) <= (7/2) mu and slides at g' (sin - mu cos) above, and stays on it."""
    out = run_script(tmp_path, side_wall_scene(mu, theta_deg, side)).stdout
    names, rows = thermo_table(out)
    t, vx, z = (rows[:, names.index(c)] for c in ("Time", "v_vx", "v_z"))
    slope = np.polyfit(t[1:], vx[1:], 1)[0]
    _, expected = incline_acceleration(mu, theta_deg)
    assert slope == pytest.approx(expected, rel=SLOPE_RTOL)
    wall = -4.0 + D / 2 if side == "lo" else 4.0 - D / 2
    assert np.max(np.abs(z - wall)) < 1e-9


@pytest.mark.parametrize("change, fragment", [
    ("sides -4.0 4.0 walton 0.5", "sides -4.0 -4.0 walton 0.5"),
    ("sides -4.0 4.0 walton 0.5 0.1 0.0", "sides -4.0 4.0 restitution 0.5 0.5"),
    ("contact walton 0.5 0.9 0.0", "restitution 0.7 0.5"),
], ids=["zlo-not-below-zhi", "restitution-on-sides", "restitution-on-bed"])
def test_side_walls_bad_input(tmp_path, change, fragment):
    """Side walls need zlo < zhi and the walton law on them and on the bed."""
    text = side_wall_scene(0.1, 15.0, "hi").replace(change, fragment, 1)
    assert fragment in text
    path = tmp_path / "in.sides"
    path.write_text(text)
    proc = runner.run("lmp_bedload", path, check=False, timeout=120)
    expected = ("keyword 'sides' needs zlo < zhi, got -4 -4" if "-4.0 -4.0" in fragment else
                "keyword 'sides' needs the walton law, on the side walls")
    assert_clear_lammps_error(proc, expected)


def test_slide_to_roll(tmp_path):
    """A sphere launched sliding (v0, no spin) turns to rolling at (5/7) v0 at
    t* = 2 v0 / (7 mu g), after 12 v0^2 / (49 mu g) (to one step)."""
    mu, v0, dt = 0.3, 50.0, 1e-5
    t_roll = 2 * v0 / (7 * mu * G_EFF)
    steps = int(1.3 * t_roll / dt)
    text = incline_scene(mu, 0.0, v0=v0, steps=steps, dt=dt).replace(
        "thermo_style custom step time v_vx c_omz v_y",
        "variable x equal x[1]\nthermo_style custom step time v_vx c_omz v_y v_x")
    names, rows = thermo_table(run_script(tmp_path, text).stdout)
    t, vx, omz, x = (rows[:, names.index(c)] for c in ("Time", "v_vx", "c_omz", "v_x"))
    rolling = np.abs(vx + omz * D / 2) < 1e-9 * v0
    first = int(np.argmax(rolling))
    assert rolling[first] and np.all(rolling[first:])
    assert vx[-1] == pytest.approx(5.0 / 7.0 * v0, rel=ROLL_RTOL)
    assert t[first] == pytest.approx(t_roll, abs=dt)
    assert x[first] - 5.0 == pytest.approx(12 * v0 ** 2 / (49 * mu * G_EFF), abs=dt * v0)


def pocket_scene(mu, bed, sweeps="jacobi"):
    """A grain in the pocket of two bed grains (bed 'wall': fix bedload/wall's regular bed;
    'frozen': a frozen row of the pair) and, on the frozen row, a grain on two grains in
    pockets; tilted 10 degrees (the pocket's angle is 30)."""
    theta = math.radians(10.0)
    up = D * math.sqrt(3) / 2
    if bed == "wall":
        grains = [(2 * D + D / 2, up)]
        bed_lines = f"fix bed all bedload/wall regular plane 0 diameter {D} origin 0 contact walton 0.5 {mu} 0.0"
        pair_extra = "" if sweeps == "jacobi" else f" sweeps {sweeps}"
        group = "all"
    else:
        grains = [(k * D, 0.0) for k in range(3)] + [(D / 2, up), (1.5 * D, up), (D, 2 * up)]
        bed_lines = ""
        pair_extra = " frozen row" + ("" if sweeps == "jacobi" else f" sweeps {sweeps}")
        group = "mobile"
    create = "\n".join(f"create_atoms 1 single {x!r} {y!r} 0" for x, y in grains)
    groups = ("group row id 1 2 3\ngroup mobile subtract all row" if bed == "frozen" else "")
    ids = range(4, 7) if bed == "frozen" else range(1, 2)
    prints = " ".join(f"x{i}=$(x[{i}]:%.17g) y{i}=$(y[{i}]:%.17g)" for i in ids)
    return header(dimension=2, box=f"0 {10 * D} -1 5 {-D / 2} {D / 2}") + f"""{create}
set type 1 diameter {D}
set type 1 density {SIGMA}
{groups}
pair_style bedload/restitution{pair_extra}
pair_coeff * * walton 0.5 {mu} 0.0
fix drag {group} bedload/drag fluid {RHO_DRY} 0.01 drag off addedmass 0 weight {G} {math.sin(theta)!r} {-math.cos(theta)!r} 0
{bed_lines}
fix 2d all enforce2d
timestep 1e-4
print "START {prints}"
run 10000
print "END {prints}"
"""


def positions(out, label):
    line = next(line for line in out.splitlines() if line.startswith(label + " "))
    return {k: float(v) for k, v in (w.split("=") for w in line.split()[1:])}


@pytest.mark.parametrize("sweeps", ["jacobi", "colours"])
@pytest.mark.parametrize("bed", ["wall", "frozen"])
@pytest.mark.parametrize("mu", [0.0, 0.4])
def test_no_creep_in_pockets(tmp_path, mu, bed, sweeps):
    out = run_script(tmp_path, pocket_scene(mu, bed, sweeps)).stdout
    start, end = positions(out, "START"), positions(out, "END")
    moved = max(abs(end[k] - start[k]) for k in start)
    assert moved < CREEP_FRACTION * D, (moved, start, end)


def walton_closed_form(va, wa, vb, wb, n, ma, mb, ra, rb, e_n, mu, beta0):
    """Walton's law for spheres a, b (n from b to a): new v and omega of both."""
    ia, ib = 0.4 * ma * ra ** 2, 0.4 * mb * rb ** 2
    u = va - vb - np.cross(ra * wa + rb * wb, n)
    un = u @ n
    ut = u - un * n
    A = 1 / ma + 1 / mb
    B = A + ra ** 2 / ia + rb ** 2 / ib
    psi1 = np.linalg.norm(ut) / -un
    beta = min(beta0, -1 + mu * (1 + e_n) * (B / A) / psi1)
    p = -(1 + e_n) * un / A * n - (1 + beta) / B * ut
    return (va + p / ma, wa - ra / ia * np.cross(n, p), vb - p / mb, wb - rb / ib * np.cross(n, p))


@pytest.mark.parametrize("mu", [0.05, 0.4])
def test_binary_impact_is_walton(tmp_path, mu):
    """Two unequal spinning grains colliding obliquely in 3d, no weight: the solve of an
    isolated contact is Walton's law, momentum and energy as it gives them."""
    e_n, beta0 = 0.6, 0.35
    xa, xb = np.array([5.0, 5.0, 0.0]), np.array([5.0 + 0.4, 5.0 - 0.3, 0.1])
    da, db = 0.5, 0.4
    va, vb = np.array([1.0, -2.0, 0.5]), np.array([-0.5, 1.5, 0.0])
    wa, wb = np.array([3.0, -1.0, 2.0]), np.array([0.0, 4.0, -2.0])
    # start just touching along the line of centres (plus a step's worth of approach)
    direction = (xb - xa) / np.linalg.norm(xb - xa)
    xb = xa + direction * ((da + db) / 2 + 1e-6)
    text = header(boundary="p p p") + f"""create_atoms 1 single {xa[0]!r} {xa[1]!r} {xa[2]!r}
create_atoms 1 single {xb[0]!r} {xb[1]!r} {xb[2]!r}
set atom 1 diameter {da} density {SIGMA} vx {va[0]} vy {va[1]} vz {va[2]} omega {wa[0]} {wa[1]} {wa[2]}
set atom 2 diameter {db} density 1.7 vx {vb[0]} vy {vb[1]} vz {vb[2]} omega {wb[0]} {wb[1]} {wb[2]}
pair_style bedload/restitution
pair_coeff * * walton {e_n} {mu} {beta0}
fix drag all bedload/drag fluid {RHO_DRY} 0.01 drag off addedmass 0
timestep 1e-4
run 1
print "A $(vx[1]:%.17g) $(vy[1]:%.17g) $(vz[1]:%.17g) B $(vx[2]:%.17g) $(vy[2]:%.17g) $(vz[2]:%.17g)"
write_dump all custom final.dump id omegax omegay omegaz modify format float %.17g
"""
    out = run_script(tmp_path, text).stdout
    words = next(line for line in out.splitlines() if line.startswith("A ")).split()
    va2, vb2 = np.array(words[1:4], float), np.array(words[5:8], float)
    rows = np.loadtxt(tmp_path / "final.dump", skiprows=9)
    rows = rows[np.argsort(rows[:, 0])]
    wa2, wb2 = rows[0, 1:4], rows[1, 1:4]
    ma = SIGMA * math.pi / 6 * da ** 3
    mb = 1.7 * math.pi / 6 * db ** 3
    n = (xa - xb) / np.linalg.norm(xa - xb)
    expected = walton_closed_form(va, wa, vb, wb, n, ma, mb, da / 2, db / 2, e_n, mu, beta0)
    scale = np.linalg.norm(va) + np.linalg.norm(vb) + np.linalg.norm(wa) + np.linalg.norm(wb)
    for got, want in zip((va2, wa2, vb2, wb2), expected):
        np.testing.assert_allclose(got, want, rtol=0, atol=IMPACT_ATOL * scale)
    np.testing.assert_allclose(ma * va2 + mb * vb2, ma * va + mb * vb, rtol=0,
                               atol=IMPACT_ATOL * scale * ma)


# a grain (speed v) striking the end of a resting chain of four touching grains, all equal,
# frictionless, e_n = 0.5, no weight: with impact_depth N the impact meets the first N + 1
# grains of the chain as one body of mass M = (N + 1) m (the impactor leaves at
# v (m - e_n M) / (m + M), they at v (1 + e_n) m / (m + M)); then every contact is plastic,
# so the chain's grains share the momentum and an impactor that catches up joins them (its
# gap, 1e-9 cm, may close within the step: 1e-5 cm/s).
# (impactor, chain) final speeds in units of v.
CHAIN_SPEEDS = {"0": (0.2, 0.2), "1": (0.0, 0.25), "2": (-0.125, 0.28125), "3": (-0.2, 0.3),
                "all": (-0.2, 0.3)}
CHAIN_RTOL = 1e-5          # the solve's stopping rule: 1e-6 of the impact's approach


@pytest.mark.parametrize("depth", sorted(CHAIN_SPEEDS))
def test_impact_depth_on_a_chain(tmp_path, depth):
    """keyword impact_depth: how far into a resting chain an impact reaches, against the
    closed form of a rigid cluster followed by plastic contacts; momentum conserved."""
    speed = 10.0
    chain = [2.5, 3.0, 3.5, 4.0]
    text = header(boundary="p p p") + f"""create_atoms 1 single {2.0 - 1e-9!r} 5 0
""" + "\n".join(f"create_atoms 1 single {x!r} 5 0" for x in chain) + f"""
set type 1 diameter {D} density {SIGMA}
set atom 1 vx {speed}
pair_style bedload/restitution sweeps colours impact_depth {depth}
pair_coeff * * walton 0.5 0.0 0.0
fix drag all bedload/drag fluid {RHO_DRY} 0.01 drag off addedmass 0
timestep 1e-4
run 1
print "V $(vx[1]:%.17g) $(vx[2]:%.17g) $(vx[3]:%.17g) $(vx[4]:%.17g) $(vx[5]:%.17g)"
"""
    out = run_script(tmp_path, text).stdout
    got = np.array(next(line for line in out.splitlines() if line.startswith("V ")).split()[1:],
                   float) / speed
    impactor, grains = CHAIN_SPEEDS[depth]
    np.testing.assert_allclose(got, [impactor] + [grains] * 4, rtol=0, atol=CHAIN_RTOL)
    assert got.sum() == pytest.approx(1.0, abs=1e-12)


def pour_scene(steps, sweeps="jacobi"):
    """Grains poured from a narrow lattice onto a frozen rough bottom in a closed box (no
    periodic boundaries: shrink-wrapped, so grains that roll off the bottom stay in it), mu =
    0.4, in still water. Every grain is created by itself, so
    that atom IDs do not depend on the rank count."""
    bottom = [(0.25 + 0.5 * i, 0.25 + 0.02 * ((7 * i + 3 * k) % 5), 0.25 + 0.5 * k)
              for i in range(16) for k in range(16)]
    source = [(3.0 + 0.55 * i, 3.0 + 0.55 * j, 3.0 + 0.55 * k)
              for j in range(15) for i in range(4) for k in range(4)]
    create = "\n".join(f"create_atoms {kind} single {x!r} {y!r} {z!r}"
                        for kind, grains in ((2, bottom), (1, source)) for x, y, z in grains)
    return header(boundary="m m m", box="0 8 0 12 0 8", types=2) + f"""{create}
set type 1 diameter {D}
set type 2 diameter {D}
set type * density {SIGMA}
group bottom type 2
group grains type 1
pair_style bedload/restitution frozen bottom sweeps {sweeps}
pair_coeff * * walton 0.5 0.4 0.0
fix drag grains bedload/drag fluid 1.0 0.01 drag linear 0.4 24 addedmass 0.5 weight {G} 0 -1 0
timestep 5e-4
run {steps}
write_dump grains custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"""


def final_atoms_on(tmp_path, text, nprocs):
    """The atom rows of final.dump after `text` on 1 rank and on `nprocs` ranks."""
    rows = []
    for name, ranks in (("one", 1), ("many", nprocs)):
        folder = tmp_path / name
        folder.mkdir()
        run_script(folder, text, nprocs=ranks)
        rows.append((folder / "final.dump").read_text().split("ITEM: ATOMS")[1])
    return rows


@pytest.mark.parametrize("nprocs, sweeps", [(2, "jacobi"), (4, "jacobi"), (2, "colours"),
                                            (4, "colours")])
def test_pour_same_on_any_rank_count(tmp_path, nprocs, sweeps):
    """The same pour gives bitwise the same state on 1 and on several ranks, with either
    kind of sweeps."""
    one, many = final_atoms_on(tmp_path, pour_scene(400, sweeps), nprocs)
    assert one == many


@pytest.mark.parametrize("split", ["runs", "restart"])
def test_warm_starts_survive_runs_and_restarts(tmp_path, split):
    """The solve's warm starts move with the grains and go into restart files: the pour in
    two runs, on 2 ranks, or continued from a restart file, gives bitwise the state of one
    run on 1 rank (with cold starts at the second run the states differ)."""
    total, split_at = 400, 300    # by step 300 many grains rest on the bottom and each other
    whole = pour_scene(total)
    one = tmp_path / "one"
    one.mkdir()
    run_script(one, whole)
    two = tmp_path / "two"
    two.mkdir()
    if split == "runs":
        run_script(two, whole.replace(f"run {total}", f"run {split_at}\nrun {total - split_at}"), nprocs=2)
    else:
        first, dump = whole.split(f"run {total}")
        run_script(two, first + f"run {split_at}\nwrite_restart pour.restart\n", name="in.first")
        second = f"""read_restart pour.restart
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
group bottom type 2
group grains type 1
pair_style bedload/restitution frozen bottom
fix drag grains bedload/drag fluid 1.0 0.01 drag linear 0.4 24 addedmass 0.5 weight {G} 0 -1 0
timestep 5e-4
run {total - split_at}{dump}"""
        run_script(two, second, name="in.second")
    assert (one / "final.dump").read_text().split("ITEM: ATOMS")[1] == \
        (two / "final.dump").read_text().split("ITEM: ATOMS")[1]


def test_friction_example(tmp_path):
    """examples/friction/in.friction: grain 1 rolls at (5/7) g' sin(theta), grain 2 ends
    rolling without slip."""
    path = example_copy(tmp_path, "friction", "in.friction")
    out = runner.run("lmp_bedload", path).stdout
    lines = [line for line in out.splitlines() if line.startswith("BEDLOAD ")]
    measured, expected = (float(v) for v in re.findall(r"= ([-\d.]+)", lines[0]))
    assert measured == pytest.approx(expected, rel=SLOPE_RTOL)
    assert float(re.search(r"at the end (\S+) cm/s", lines[1]).group(1)) == 0.0


@pytest.mark.parametrize("depth", ["0", "1", "2", "all"])
def test_impact_depth_example(tmp_path, depth):
    """examples/friction/in.impact_depth: the chain's speeds are its printed closed form."""
    path = example_copy(tmp_path, "friction", "in.impact_depth")
    out = runner.run("lmp_bedload", path, variables={"depth": depth}).stdout
    lines = [line for line in out.splitlines() if line.startswith("BEDLOAD ")]
    assert len(lines) == 2
    for line in lines:
        speeds = [float(v) for v in re.findall(r"(-?\d+\.\d+)", line)]
        *measured, expected = speeds
        np.testing.assert_allclose(measured, expected, rtol=0, atol=CHAIN_RTOL * 10.0)


def test_restart_keeps_the_walton_law(tmp_path):
    """A restart file carries each type pair's law and coefficients: after read_restart
    (pair_coeff not given again) the grain still rolls at (5/7) g' sin(theta)."""
    first = incline_scene(0.4, 15.0, steps=100).replace(
        "run 100", "run 100\nwrite_restart incline.restart")
    run_script(tmp_path, first, name="in.first")
    theta = math.radians(15.0)
    second = f"""read_restart incline.restart
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
pair_style bedload/restitution
fix drag all bedload/drag fluid {RHO_DRY} 0.01 drag off addedmass 0 weight {G} {math.sin(theta)!r} {-math.cos(theta)!r} 0
fix bed all bedload/wall flat plane 0 contact walton 0.5 0.4 0.0
variable vx equal vx[1]
thermo_style custom step time v_vx
thermo_modify format float %.17g
thermo 1
run 200
write_data after.data pair ij
"""
    names, rows = thermo_table(run_script(tmp_path, second, name="in.second").stdout)
    t, vx = rows[:, names.index("Time")], rows[:, names.index("v_vx")]
    slope = np.polyfit(t[1:], vx[1:], 1)[0]
    assert slope == pytest.approx(5.0 / 7.0 * G_EFF * math.sin(theta), rel=SLOPE_RTOL)
    assert "1 1 walton 0.5 0.4 0" in (tmp_path / "after.data").read_text()


def solve_outputs(out):
    """The thermo rows of a run with thermo_style custom step c_p[7] c_p[9] c_p[10] c_p[11]
    c_p[14] (sweeps, overlap, missed, at the budget, residual at exit)."""
    rows = []
    for line in out.splitlines():
        words = line.split()
        if len(words) == 6:
            try:
                rows.append([float(w) for w in words])
            except ValueError:
                pass
    return np.array(rows)


@pytest.mark.parametrize("sweeps", ["jacobi", "colours"])
def test_sweep_budget(tmp_path, sweeps):
    """A small budget (iterations 3) on the pour: every solve with resting contacts stops at
    the budget, the residual at exit (c_ID[14]) says by how much, and the position phase
    still keeps every overlap within the tolerance. With the default budget (1000) fewer
    solves stop there, and those that do not end within the solve's tolerance (1e-6 of the
    fastest approach or 3e-8 of g' dt and the approach speeds: here below 1e-4 cm/s)."""
    monitor = """compute p all pair bedload/restitution
thermo_style custom step c_p[7] c_p[9] c_p[10] c_p[11] c_p[14]
thermo_modify format float %.10g
thermo 1
run"""
    text = pour_scene(300, sweeps).replace("run", monitor, 1)
    budget = solve_outputs(run_script(tmp_path, text.replace(
        f"sweeps {sweeps}", f"sweeps {sweeps} iterations 3")).stdout)
    full = solve_outputs(run_script(tmp_path, text).stdout)
    assert len(budget) == len(full) == 301
    step, sweeps_run, overlap, missed, capped, residual = budget.T
    assert sweeps_run.max() == 3
    assert capped[-1] >= 50                                # many solves at the budget
    capped_budget = capped[-1]
    assert residual[sweeps_run == 3].max() > 1e-4          # and it shows
    assert missed[-1] == 0 and overlap.max() <= 0.01 * (1 + 1e-9)
    step, sweeps_run, overlap, missed, capped, residual = full.T
    converged = sweeps_run < 1000
    assert capped[-1] == np.count_nonzero(~converged) < capped_budget
    assert sweeps_run.max() > 3
    assert 0.0 < residual[converged].max() <= 1e-4


def periodic_landing_scene(steps, impact_depth="all"):
    """Grains on a lattice falling together onto a flat walton bed in a cell periodic in x
    and z (so that on one rank every ghost is a periodic image). Every grain is created by
    itself, at rest, moved off the lattice by a fixed pattern (velocity create would not
    do: it scales to its temperature by a sum over the ranks), so that neither the state
    nor the atom IDs depend on the rank count."""
    grains = [(0.275 + 0.55 * i + 0.01 * ((7 * i + 3 * j + 5 * k) % 5 - 2), 0.6 + 0.55 * j,
               0.275 + 0.55 * k + 0.01 * ((3 * i + 5 * j + 7 * k) % 5 - 2))
              for j in range(6) for i in range(7) for k in range(7)]
    create = "\n".join(f"create_atoms 1 single {x!r} {y!r} {z!r}" for x, y, z in grains)
    return header(box="0 3.85 -0.5 6 0 3.85") + f"""{create}
set type 1 diameter {D} density {SIGMA}
neighbor 0.25 bin
pair_style bedload/restitution sweeps colours impact_depth {impact_depth}
pair_coeff * * walton 0.5 0.4 0.0
fix drag all bedload/drag fluid 1.0 0.01 addedmass 0.5 weight {G} 0 -1 0
fix bed all bedload/wall flat plane 0.0 contact walton 0.5 0.4 0.0
fix lid all wall/reflect yhi EDGE
timestep 1e-3
run {steps}
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"""


@pytest.mark.parametrize("nprocs, impact_depth", [(2, "all"), (4, "all"), (2, "1"), (4, "2")])
def test_periodic_landing_same_on_any_rank_count(tmp_path, nprocs, impact_depth):
    """With periodic boundaries one rank copies the periodic images the colours change
    itself instead of communicating; the landing gives bitwise the states of 2 and 4
    ranks, which communicate. With an impact stage, its hops are counted across ranks."""
    one, many = final_atoms_on(tmp_path, periodic_landing_scene(300, impact_depth), nprocs)
    assert one == many
    assert len(one.splitlines()) > 290
