"""Each example's fresh output against physics, with explicit tolerances; test_examples.py
compares the same runs with the reference logs, which only catches changes.

    drag        a settling grain and grains taking up the log-law flow: the closed forms of
                Eq. 1 (doc/model.md) at every thermo row
    wall        every bed contact obeys Eq. 3 at a bed grain of the regular bed; every hop
                follows Eq. 1, integrated here independently from its take-off state
    bedload     the same for the main job's single-grain stage (100 grains), and no grain
                centre ever inside a bed grain
    compare     momentum, restitution and energy of the binary collisions (Part A, and every
                collision of Part B's event file), no grain through the frozen bed; pair
                granular: momentum, Hertz's contact time, agreement with bedload/restitution
                and with doc/pair_bedload_restitution.rst's table
    landing3d   free fall by Eq. 1 until the first layer lands, mechanical energy never
                gained, overlaps within the tolerance; a smaller lattice comes to rest

CGS units throughout (cm, g, s). The material and flow are potentials/bedload_reference.cgs's
(scenes.REFERENCE); what a test takes from an example's script (a pair coefficient, an
impact speed) says so.
"""

import functools
import math
import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from bedload import paths
from bedload.physics import BedRow, log_law_velocity, submerged_gravity
from bedload.readers import read_collision_events, read_frames, read_summary, read_wall_events
from scenes import REFERENCE
import test_examples
from test_examples import key_lines

D = REFERENCE["d"]                                # grain diameter (cm)
RHO = REFERENCE["rho"]                            # fluid density (g/cm^3)
SIGMA_REL = REFERENCE["sigma_rel"]
SIGMA = SIGMA_REL * RHO                           # grain density (g/cm^3)
NU, G, CM = REFERENCE["nu"], REFERENCE["g"], REFERENCE["cm"]
CD_INF, C_RE, KAPPA = REFERENCE["cd_inf"], REFERENCE["c_re"], REFERENCE["kappa"]
KS = D                                            # roughness k_s = d (the reference file's)
VOLUME = math.pi / 6 * D**3                       # cm^3
MASS = SIGMA * VOLUME                             # g
INERTIAL = (SIGMA + CM * RHO) * VOLUME            # g: grain plus added mass, Eq. 1's left side
WEIGHT = (SIGMA - RHO) * VOLUME * G               # dyn: submerged weight
G_EFF = submerged_gravity(G, SIGMA_REL, CM)       # cm/s^2: g', the weight over M
# Eq. 1 with Eq. 2 over the inertial mass: du/dt = K (C_Dinf |s| + c_re nu / d) s - g' y
# for the slip s = U - u; K = rho (pi/4) d^2 / (2 M) (1/cm)
DRAG_K = 0.5 * RHO * math.pi / 4 * D**2 / INERTIAL
QUADRATIC = DRAG_K * CD_INF                       # 1/cm
LINEAR = DRAG_K * C_RE * NU / D                   # 1/s
PAIR_TOLERANCE = 0.01                             # pair bedload/restitution's default overlap
RANKS = [1, pytest.param(2, marks=pytest.mark.mpi)]


@pytest.fixture(scope="session")
def example_output(tmp_path_factory):
    """example_output(runner, name, nprocs, variables=None) -> (log text, folder): the runs of
    test_examples.py, made once per session."""
    return functools.partial(test_examples.shared_run, tmp_path_factory)


# -- closed forms and an independent integrator of Eq. 1 ----------------------------------------

def settling(t):
    """(speed, distance fallen, terminal speed) at times t of a grain released at rest in
    still water: Eq. 1 is dw/dt = g' - b w - a w^2 = -a (w - w+)(w - w-), whose solution
    from w = 0 is w = (w+ - q w-)/(1 - q), q = (w+/w-) exp(-a (w+ - w-) t)."""
    t = np.asarray(t, float)
    root = math.sqrt(LINEAR**2 + 4 * QUADRATIC * G_EFF)
    w_plus, w_minus = (-LINEAR + root) / (2 * QUADRATIC), (-LINEAR - root) / (2 * QUADRATIC)
    q0 = w_plus / w_minus
    q = q0 * np.exp(-QUADRATIC * (w_plus - w_minus) * t)
    speed = (w_plus - q * w_minus) / (1 - q)
    fallen = w_plus * t + np.log((1 - q) / (1 - q0)) / QUADRATIC
    return speed, fallen, w_plus


def taking_up(t, flow):
    """Velocity at times t of a grain released at rest (weight off) in a uniform flow: the
    slip s obeys ds/dt = -b s - a s^2, so s = b U e^(-bt) / (b + a U (1 - e^(-bt)))."""
    decay = np.exp(-LINEAR * np.asarray(t, float))
    return flow - LINEAR * flow * decay / (LINEAR + QUADRATIC * flow * (1 - decay))


def log_law(y, ustar):
    """U(y) of the reference flow with shear velocity u* (cm/s)."""
    return log_law_velocity(y, ustar, KAPPA, KS)


def _rates(state, ustar):
    _, y, u, v = state.T
    sx, sy = log_law(y, ustar) - u, -v
    f = DRAG_K * (CD_INF * np.hypot(sx, sy) + C_RE * NU / D)
    return np.column_stack([u, v, f * sx, f * sy - G_EFF])


def _rk4(state, h, ustar, substeps):
    h = (np.asarray(h, float) / substeps)[:, None]
    for _ in range(substeps):
        k1 = _rates(state, ustar)
        k2 = _rates(state + h / 2 * k1, ustar)
        k3 = _rates(state + h / 2 * k2, ustar)
        k4 = _rates(state + h * k3, ustar)
        state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return state


def fly(start, t0, t1, dt, ustar, substeps=8):
    """Hops by Eq. 1 in the log-law flow from take-off states `start` (rows x, y, u, v) at
    times t0 to times t1, by RK4 at dt/substeps: (states at t1, highest y of the take-off
    point and the ends of the simulation's steps in between: the hop height as fix
    bedload/wall samples it)."""
    state, now, top = start.copy(), t0.copy(), start[:, 1].copy()
    grid = (np.floor(t0 / dt + 1e-9) + 1) * dt    # the first step end after take-off
    while True:
        flying = grid < t1 - 1e-12
        if not flying.any():
            break
        target = np.where(flying, grid, now)
        state, now = _rk4(state, target - now, ustar, substeps), target
        top = np.where(flying, np.maximum(top, state[:, 1]), top)
        grid = grid + dt
    return _rk4(state, t1 - now, ustar, substeps), top


# -- reading the outputs ------------------------------------------------------------------

def thermo(log, block):
    """{column: values} of thermo block `block` of a log."""
    header, rows = key_lines(log)[0][block]
    return {name: rows[:, k] for k, name in enumerate(header)}


def timestep(log):
    """The last time step the log's script set (s)."""
    return float(re.findall(r"^timestep\s+(\S+)", log, re.M)[-1])


def summary_numbers(log, prefix):
    """The numbers of the log's 'BEDLOAD ...' lines starting with prefix, in order."""
    lines = [line for line in log.splitlines() if line.startswith(prefix)]
    assert lines, prefix
    return lines, [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?",
                                                " ".join(lines))]


# -- the bed: Eq. 3 and the hops --------------------------------------------------------------

def check_rebounds(contacts, e, f, bed):
    """Every contact with the regular bed `bed` (a BedRow): approaching, by Eq. 3
    (v_out = e (v.t) t - f (v.n) n), at contact distance d from a bed grain's centre."""
    alpha = np.radians(contacts["alpha"])
    n = np.column_stack([-np.sin(alpha), np.cos(alpha)])      # doc/model.md, section 2
    t = np.column_stack([np.cos(alpha), np.sin(alpha)])
    v_in = np.column_stack([contacts["u_in"], contacts["v_in"]])
    v_out = np.column_stack([contacts["u_out"], contacts["v_out"]])
    speed = np.linalg.norm(v_in, axis=1)
    assert np.all(np.sum(v_in * n, axis=1) < 0)             # only approaching grains touch
    # Eq. 3, to the digits of the event file (alpha has 10): 1e-8 of the speed
    np.testing.assert_allclose(np.sum(v_out * t, axis=1) / speed,
                               e * np.sum(v_in * t, axis=1) / speed, rtol=0, atol=1e-8)
    np.testing.assert_allclose(np.sum(v_out * n, axis=1) / speed,
                               -f * np.sum(v_in * n, axis=1) / speed, rtol=0, atol=1e-8)
    # the point d back along n is a bed grain's centre (within 1e-8 cm)
    centre = np.column_stack([contacts["x"], contacts["y"]]) - D * n
    assert np.all(bed.nearest_distance(centre[:, 0], centre[:, 1]) < 1e-8)


def hops_from_contacts(contacts, hops):
    """Indices (take-off contact, landing contact, hop) of the hops that run from one bed
    contact to the next (not those from lift-off after rest, nor from or to two contacts
    at one moment)."""
    by_grain = {}
    for k, (gid, time) in enumerate(zip(contacts["id"], contacts["time"])):
        by_grain.setdefault(gid, []).append((time, k))
    by_grain = {gid: (np.array([t for t, _ in v]), [k for _, k in v])
                for gid, v in by_grain.items()}
    starts, ends, chosen = [], [], []
    for j, (gid, time, duration) in enumerate(zip(hops["id"], hops["time"], hops["duration"])):
        if gid not in by_grain:
            continue
        times, index = by_grain[gid]
        take_off = np.flatnonzero(np.abs(times - (time - duration)) < 1e-9)
        landing = np.flatnonzero(np.abs(times - time) < 1e-9)
        if len(take_off) == 1 and len(landing) == 1:
            starts.append(index[take_off[0]])
            ends.append(index[landing[0]])
            chosen.append(j)
    return np.array(starts, int), np.array(ends, int), np.array(chosen, int)


def check_hops(contacts, hops, dt, ustar, lid=None):
    """Each hop between two bed contacts against Eq. 1 integrated from its take-off state:
    landing point and velocity, and its height. Returns how many were checked."""
    start, end, hop = hops_from_contacts(contacts, hops)
    c0 = {name: values[start] for name, values in contacts.items()}
    c1 = {name: values[end] for name, values in contacts.items()}
    hops = {name: values[hop] for name, values in hops.items()}
    # the hop's records agree with its two contacts (event file digits)
    np.testing.assert_allclose(hops["x_start"], c0["x"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(hops["length"], c1["x"] - c0["x"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(hops["duration"], c1["time"] - c0["time"], rtol=0, atol=1e-9)
    state, top = fly(np.column_stack([c0["x"], c0["y"], c0["u_out"], c0["v_out"]]),
                     c0["time"], c1["time"], dt, ustar)
    keep = np.ones(len(top), bool)
    if lid is not None:    # a hop that reached the lid (fix wall/reflect) left Eq. 1
        keep = top < lid - D / 2 - 0.01
    duration = hops["duration"]
    # The step with a contact moves the grain on from the contact with its new velocity:
    # that velocity is off by up to a half step of submerged weight, g' dt / 2 (0.34 cm/s at
    # run 1's Eq. 7 step; measured at most 0.17), and the position by that times the hop's
    # duration plus one step's fall, g' dt^2 (measured at most half of it). A drag 10% off
    # or a g' 5% off exceeds these 2 to 4 times (measured on the wall example).
    velocity_tol = G_EFF * dt / 2
    position_tol = G_EFF * dt / 2 * duration + G_EFF * dt**2
    for k, (got, tol) in enumerate(((c1["x"], position_tol), (c1["y"], position_tol),
                                    (c1["u_in"], velocity_tol), (c1["v_in"], velocity_tol))):
        miss = np.abs(state[:, k] - got)[keep] / (tol[keep] if np.ndim(tol) else tol)
        assert np.all(miss <= 1), f"landing {'xyuv'[k]}: {miss.max():.2f} of the tolerance"
    miss = np.abs(top - hops["height"])[keep] / position_tol[keep]
    assert np.all(miss <= 1), f"height: {miss.max():.2f} of the tolerance"
    return int(keep.sum())


# -- drag ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("nprocs", RANKS)
def test_drag_example_follows_the_closed_forms_of_eq1(example_output, lammps_runner, nprocs):
    log, _ = example_output(lammps_runner, "drag", nprocs)
    part1, part2 = thermo(log, 0), thermo(log, 1)
    # Part 1: released at rest, settling; the integrator's error at dt = 1e-3 s is 1.5e-6
    # of the terminal speed (second order: 4e-7 at dt/2)
    speed, _, terminal = settling(part1["Time"])
    assert len(speed) > 100
    np.testing.assert_allclose(part1["v_w"], speed, rtol=0, atol=1e-5 * terminal)
    assert part1["v_w"][-1] == pytest.approx(terminal, rel=1e-6)
    # Part 2: in.drag's grains 1 and 4 at y = 0.5 and 3 cm, released at rest in the log-law
    # flow of run 1, weight off: the closed form to the 8 printed digits
    ustar = REFERENCE["ustar_1"]
    t = part2["Time"] - part2["Time"][0]
    for column, y in (("v_u1", 0.5), ("v_u4", 3.0)):
        flow = float(log_law(y, ustar))
        np.testing.assert_allclose(part2[column], taking_up(t, flow), rtol=0, atol=1e-6 * flow)
    # the response time M / (3 pi rho nu d) is 4.3 s: 30 s take up all but 1e-5 of U
    assert part2["v_u4"][-1] == pytest.approx(float(log_law(3.0, ustar)), rel=2e-5)


# -- the bed --------------------------------------------------------------------------------------

@pytest.mark.parametrize("nprocs", RANKS)
def test_wall_example_rebounds_by_eq3_and_hops_by_eq1(example_output, lammps_runner, nprocs):
    log, folder = example_output(lammps_runner, "wall", nprocs)
    contacts, hops = read_wall_events(folder / "wall.events")
    assert len(contacts["time"]) > 300 and len(hops["time"]) > 300
    bed = BedRow.regular(40 * D, D)                   # in.wall's 40 bed grains
    check_rebounds(contacts, REFERENCE["e_regular"], REFERENCE["f_regular"], bed)
    # most hops run from contact to contact (the others start from rest)
    checked = check_hops(contacts, hops, timestep(log), REFERENCE["ustar_1"])
    assert checked > 0.9 * len(hops["time"])
    # the printed means are those of the events (2 decimals)
    _, numbers = summary_numbers(log, "BEDLOAD wall example")
    assert numbers[2:4] == [len(contacts["time"]), len(hops["time"])]
    assert numbers[4] == pytest.approx(np.mean(hops["length"]) / D, abs=0.006)
    assert numbers[5] == pytest.approx(np.mean(hops["height"]) / D, abs=0.006)


@pytest.mark.parametrize("nprocs", RANKS)
def test_bedload_example_rebounds_by_eq3_hops_by_eq1_and_stays_out_of_the_bed(
        example_output, lammps_runner, nprocs):
    log, folder = example_output(lammps_runner, "bedload", nprocs)
    summary = read_summary(folder / "summary.txt")
    contacts, hops = read_wall_events(folder / "wall.events")
    assert len(contacts["time"]) > 3000
    bed = BedRow.regular(summary["length"], D)
    check_rebounds(contacts, REFERENCE["e_regular"], REFERENCE["f_regular"], bed)
    checked = check_hops(contacts, hops, summary["dt"], summary["ustar"], lid=REFERENCE["h_1"])
    assert checked > 0.9 * len(hops["time"])
    # no grain centre closer than d to a bed grain's centre in any frame (dump digits: 10)
    frames = read_frames(folder / "grains.dump.gz")
    assert len(frames) > 100
    for frame in frames:
        assert np.all(bed.nearest_distance(frame["x"], frame["y"]) >= D * (1 - 1e-8))


# -- pair: in.compare -------------------------------------------------------------------------

# in.compare's scene: grains at 30 and -20 cm/s head-on, a grain at 50 cm/s onto a frozen one;
# f_p 0.8 grain-grain and 0.4 grain-bed (e_p 1); pair granular at E = 1e9 dyn/cm^2, Poisson 0.3
IMPACT = 50.0
F_GRAINS, F_BED = 0.8, 0.4
YOUNG, POISSON = 1e9, 0.3


def head_on(log):
    """Part A's rows: the pair's momentum and kinetic energy must be those of a binary
    collision of equal grains with the measured restitution; returns (e grain-grain,
    e grain-bed)."""
    rows = thermo(log, 0)
    e_grains, e_bed = rows["v_relv"][-1] / IMPACT, rows["v_vbed"][-1] / IMPACT
    assert rows["v_relv"][0] == pytest.approx(-IMPACT, rel=1e-12)
    assert 0 < e_grains < 1 and 0 < e_bed < 1
    # momentum of the pair, before, during and after (8 printed digits)
    np.testing.assert_allclose(rows["v_px"], MASS * (30.0 - 20.0), rtol=1e-7)
    # kinetic energy: the centre of mass keeps its share, the relative motion loses
    # 1/2 (m/2) (1 - e^2) w^2
    lost = 0.5 * (MASS / 2) * (1 - e_grains**2) * IMPACT**2
    assert rows["v_kepair"][-1] == pytest.approx(rows["v_kepair"][0] - lost, rel=1e-7)
    return e_grains, e_bed


@pytest.mark.parametrize("nprocs", RANKS)
def test_compare_example_collisions_conserve_momentum_with_the_asked_restitution(
        example_output, lammps_runner, nprocs):
    log, folder = example_output(lammps_runner, "compare", nprocs)
    # Part A: the hard-sphere style gives exactly the restitution asked
    e_grains, e_bed = head_on(log)
    assert e_grains == pytest.approx(F_GRAINS, abs=1e-7)
    assert e_bed == pytest.approx(F_BED, abs=1e-7)
    # Part B: every binary collision of the event file (equal grains; bed grains frozen)
    events = read_collision_events(folder / "collisions.txt")
    assert len(events["time"]) > 1000

    def velocities(grain, after=""):
        return np.column_stack([events[f"{axis}{grain}{after}"] for axis in "uvw"])

    va, vb, va2, vb2 = (velocities("a"), velocities("b"), velocities("a", "_after"),
                        velocities("b", "_after"))
    frozen_a = np.all(va == 0, axis=1) & np.all(va2 == 0, axis=1)
    frozen_b = np.all(vb == 0, axis=1) & np.all(vb2 == 0, axis=1)
    frozen = frozen_a | frozen_b
    assert 100 < frozen.sum() < len(frozen) - 100    # both kinds happen
    w, w2 = va - vb, va2 - vb2
    speed = np.linalg.norm(w, axis=1)
    # e_p = 1: the impulse is along the normal, so the normal is the change of w
    n = (w2 - w) / np.linalg.norm(w2 - w, axis=1)[:, None]
    f = np.where(frozen, F_BED, F_GRAINS)
    np.testing.assert_allclose(np.sum(w2 * n, axis=1) / speed,
                               -f * np.sum(w * n, axis=1) / speed, rtol=0, atol=1e-10)
    np.testing.assert_allclose((va2 + vb2)[~frozen], (va + vb)[~frozen], rtol=0,
                               atol=1e-10 * speed.max())
    # that normal runs through the frozen bed grain's centre (x = (k + 1/2) d, y = 0):
    # the contact point is the other grain's centre plus d/2 towards it
    point = np.column_stack([events["x"], events["y"]])[frozen]
    sign = np.where(frozen_a[frozen], 1.0, -1.0)[:, None]    # n points from b to a
    centre = point + sign * (D / 2) * n[frozen, :2]
    row = BedRow.regular(20.0, D)                            # in.compare's frozen row
    assert np.all(row.nearest_distance(centre[:, 0], centre[:, 1]) < 1e-9)
    # no grain through the frozen row: centres above its pockets, at the overlap tolerance
    saltation = thermo(log, 1)
    pocket = math.sqrt((D * (1 - PAIR_TOLERANCE))**2 - (D / 2)**2)
    assert np.all(saltation["v_ymin"] >= pocket)


def doc_table():
    """{row label: [cell text per column]} of the simple table of 'Relation to pair_style
    granular' in doc/pair_bedload_restitution.rst (columns cut at its rule's gaps; a line
    with an empty first column continues the row above)."""
    text = (paths.root() / "doc" / "pair_bedload_restitution.rst").read_text()
    lines = text[text.index("Relation to pair_style granular"):].splitlines()
    rules = [k for k, line in enumerate(lines) if re.fullmatch(r"=+( +=+)+", line)]
    assert len(rules) >= 3, "the table's three rules"
    spans = [m.span() for m in re.finditer(r"=+", lines[rules[0]])]
    rows = []
    for line in lines[rules[1] + 1:rules[2]]:
        cells = [line[a:b if k < len(spans) - 1 else None].strip()
                 for k, (a, b) in enumerate(spans)]
        if cells[0] or not rows:
            rows.append(cells)
        else:
            rows[-1] = [f"{old} {new}".strip() for old, new in zip(rows[-1], cells)]
    return {cells[0]: cells[1:] for cells in rows}


def cell_numbers(cell):
    return [float(x) for x in re.findall(r"\d+\.?\d*(?:e[-+]?\d+)?", cell)]


def test_compare_example_granular_against_hertz_restitution_and_the_doc(
        example_output, lammps_runner):
    hard, _ = example_output(lammps_runner, "compare", 1)
    soft, _ = example_output(lammps_runner, "compare", 1, variables={"model": "granular"})
    # Part A: a soft contact conserves momentum too, and dissipates
    e_grains, e_bed = head_on(soft)
    # Hertz's contact time of two equal elastic spheres, 2.868 (m*^2/(R* E*^2 v))^(1/5),
    # m* = m/2, R* = d/4, E* = E / (2 (1 - nu^2)): 2.37e-4 s; damping lengthens it a little,
    # the log counts it in steps of 1e-5 s
    modulus = YOUNG / (2 * (1 - POISSON**2))
    hertz = 2.868 * ((MASS / 2)**2 / (D / 4 * modulus**2 * IMPACT))**0.2
    _, numbers = summary_numbers(soft, "BEDLOAD compare (granular): measured")
    contact_time = numbers[4]
    assert hertz < contact_time < 1.1 * hertz
    # Part B: in the same flow both carry the grains at about the same speed; the granular
    # bed contact rebounds more (e 0.64, not 0.4), so its grains hop higher
    _, hard_numbers = summary_numbers(hard, "BEDLOAD compare (restitution): dt")
    _, soft_numbers = summary_numbers(soft, "BEDLOAD compare (granular): dt")
    u_hard, h_hard = hard_numbers[-2:]
    u_soft, h_soft = soft_numbers[-2:]
    assert u_soft == pytest.approx(u_hard, rel=0.10)
    assert h_soft > h_hard
    # the doc's table quotes these runs (to its digits)
    table = doc_table()
    hard_a = summary_numbers(hard, "BEDLOAD compare (restitution): measured")[1]
    assert cell_numbers(table["normal restitution, asked 0.8, 50 cm/s"][0])[0] == \
        pytest.approx(hard_a[0], abs=1e-4)
    assert cell_numbers(table["normal restitution, asked 0.8, 50 cm/s"][1])[0] == \
        pytest.approx(e_grains, abs=1e-4)
    assert cell_numbers(table["normal restitution, asked 0.4 (bed)"][1])[0] == \
        pytest.approx(e_bed, abs=1e-4)
    assert cell_numbers(table["contact duration"][1])[0] == pytest.approx(contact_time,
                                                                          abs=1e-5)
    # Part B is chaotic: another LAMMPS version is another realisation (pair granular on
    # 4Feb2025: 142.06 cm/s and 3.99 d for the doc's 141.4 and 3.91 of 29Sep2021)
    row = [key for key in table if key.startswith("mean grain velocity")]
    assert len(row) == 1
    for cell, (u, h) in zip(table[row[0]], ((u_hard, h_hard), (u_soft, h_soft))):
        quoted = cell_numbers(cell)
        assert quoted[-2:] == [pytest.approx(u, rel=0.02), pytest.approx(h, rel=0.05)]


# -- landing3d ------------------------------------------------------------------------------------

# in.landing3d: lattice spacing 1.1 d, its lowest layer at y = 1.1 d over the flat bed at 0
SPACING = 1.1 * D


def mechanical_energy(rows):
    """(M/m) kinetic energy + submerged weight x heights (erg): drag, collisions and the bed
    only take from it (in still water d/dt of it is the drag's power, <= 0)."""
    return INERTIAL / MASS * rows["c_ke"] + WEIGHT * rows["c_ysum"]


def worst_overlap(x, box, periodic):
    """Largest overlap of two grains, as a fraction of d (0: none), minimum image along the
    periodic axes of box (rows lo, hi)."""
    lengths = box[:, 1] - box[:, 0]
    shifted = x - box[:, 0]
    wrapped = np.where(periodic, np.mod(shifted, lengths), shifted)
    size = np.where(periodic, lengths, 10 * (np.ptp(shifted, axis=0) + 1))
    tree = cKDTree(np.mod(wrapped, size), boxsize=size)
    pairs = tree.query_pairs(D * 0.999999, output_type="ndarray")
    if len(pairs) == 0:
        return 0.0
    delta = wrapped[pairs[:, 0]] - wrapped[pairs[:, 1]]
    delta -= np.where(periodic, np.round(delta / lengths) * lengths, 0.0)
    return float(np.max(1 - np.linalg.norm(delta, axis=1) / D))


def check_landing(rows, grains):
    energy = mechanical_energy(rows)
    # never gained between rows, beyond what the position projection may lift: every grain
    # by the overlap tolerance (measured: at most 3 erg for 200 grains, 0 for 2000)
    slack = grains * WEIGHT * PAIR_TOLERANCE * D
    assert np.all(np.diff(energy) <= slack)
    assert energy[-1] < energy[0]
    # overlaps within the tolerance at every row, and no step over it
    assert np.all(rows["c_pair[9]"] <= PAIR_TOLERANCE * (1 + 1e-9))
    assert rows["c_pair[10]"][-1] == 0
    return energy


@pytest.mark.parametrize("nprocs", RANKS)
def test_landing3d_falls_by_eq1_gains_no_energy_and_keeps_overlaps_small(
        example_output, lammps_runner, nprocs):
    log, folder = example_output(lammps_runner, "landing3d", nprocs)
    rows = thermo(log, 0)
    grains = 2000                                 # in.landing3d's 10 x 10 x 20 lattice
    check_landing(rows, grains)
    # free fall until the lowest layer (SPACING - d/2 above the bed) can touch it: all
    # grains together, every sum by Eq. 1 (8 printed digits of the sum of heights)
    t = rows["Time"]
    speed, fallen, _ = settling(t)
    free = fallen < SPACING - D / 2
    assert free.sum() >= 8
    drop = rows["c_ysum"][0] - rows["c_ysum"][free]
    assert np.all(np.abs(drop - grains * fallen[free]) <= 1e-4 * grains * fallen[free] + 2e-3), \
        drop / (grains * fallen[free])
    np.testing.assert_allclose(rows["c_ke"][free][1:], grains * 0.5 * MASS * speed[free][1:]**2,
                               rtol=1e-4)
    # the last frame: no pair closer than the tolerance, no grain below the bed
    final = read_frames(folder / "landing3d.dump")[-1]
    assert final.natoms == grains
    positions = np.column_stack([final["x"], final["y"], final["z"]])
    assert worst_overlap(positions, final.box, np.array([True, False, True])) <= \
        PAIR_TOLERANCE + 1e-9
    assert positions[:, 1].min() >= D / 2 * (1 - 1e-9)


def test_landing3d_small_lattice_comes_to_rest(example_output, lammps_runner):
    # 5 x 5 x 8 grains, the example's full 1.5 s
    log, _ = example_output(lammps_runner, "landing3d", 1, variables={
        "nx": 5, "nz": 5, "layers": 7, "thermo_every": 20})
    rows = thermo(log, 0)
    grains, dt = 200, timestep(log)
    check_landing(rows, grains)
    # at rest: the rms speed below 3 g' dt (resting contacts take up the speed one step of
    # submerged weight gives, 0.37 cm/s here; landing speeds are about 30 cm/s)
    rms = math.sqrt(2 * rows["c_ke"][-1] / (grains * MASS))
    assert rms < 3 * G_EFF * dt
    # a packed layer: solid fraction below the densest packing (0.7405, with the overlap
    # tolerance (1/0.99)^3 more), above random loose packing (0.55) less the top's roughness
    area = (5 * SPACING)**2
    fraction = grains * VOLUME / (area * (rows["v_ymax"][-1] + D / 2))
    assert 0.5 < fraction < 0.7405 / (1 - PAIR_TOLERANCE)**3
