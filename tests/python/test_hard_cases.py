"""Hard cases stay stable (issue 6): dense sheet flow (tau* = 1.0 and 1.5), time steps up
to 8x Eq. 7, clusters of touching grains, grains at rest on the bed, grains created
overlapping each other or the bed, stiff drag (response time 0.01 dt), grains faster than
one diameter per step, and a long run (> 10^6 particle-steps).

Each case runs the main job's input script (examples/bedload/in.bedload) through
lmp_bedload and asserts, from its outputs (tests/python/hard_cases.py):
- no NaN or infinity in the summary or any dump frame, the grain count conserved;
- no grain inside a bed grain: centre at least d (1 - 1e-6) from every bed grain centre;
- grain overlaps at the end of every dumped step at most the pair style's tolerance (1% of
  d) plus 1e-6, with the pair's default settings (10 binary rounds, then the contact
  solve), and no step counted by the pair as over the tolerance (tolerance_missed = 0);
- kinetic energy never gained in a bed contact or a grain-grain collision (relative 1e-12);
- work per step bounded: rounds per step at most the default cap of 10, bed contacts of one
  grain per step at most maxcontacts (10);
- the statistics finite and normalised: p(y) and every wall PDF integrate to 1 within 1%.
"""

import math

import numpy as np
import pytest

from bedload import invariants, model, paths, runner
from bedload.physics import BedRow
from bedload.readers import DumpFile
from bedload.layout import RunLayout
from bedload.placement import write_data as write_stage_data
from scenes import C_RE, CM, D, DENSITY, G, RHO, SIGMA_REL

SCRIPT = paths.main_script()
OVERLAP_TOLERANCE = 0.01      # pair bedload/restitution's default tolerance
ROUND_OFF = 1e-6              # of d, for positions printed with 10 digits
ENERGY_ROUND_OFF = 1e-12


def ustar_of(taustar):
    """u* of the Shields number tau* for the reference grains: sqrt(tau* (s - 1) g d)."""
    return math.sqrt(taustar * (SIGMA_REL - 1) * G * D)


USTAR_TAU1 = ustar_of(1.0)     # 28.0 cm/s: tau* = 1.0
USTAR_TAU15 = ustar_of(1.5)    # 34.3 cm/s: tau* = 1.5


def run_case(folder, grains, **variables):
    files = RunLayout(folder)
    settings = {"bl_potentials": paths.potentials(), "mode": "multi", "grains": grains,
                "length": 100, "blocks": 3, "block": 0.5, "spinup": 0.5, "trace_time": 0.02,
                "dump_time": 0.02, **files.variables()}
    settings.update(variables)
    runner.run("lmp_bedload", SCRIPT, variables=settings,
               extra_args=("-log", str(files.log), "-screen", "none"))
    return invariants.invariants(folder, grains, D)


def assert_stable(found, overlap=OVERLAP_TOLERANCE, rounds_cap=10):
    s = found["summary"]
    assert found["summary_finite"] and found["dump_finite"]
    assert found["counts"] == [found["grains"]] and s["grains"] == found["grains"]
    assert found["bed_gap_min"] >= -ROUND_OFF, found["bed_gap_min"]
    # default settings: what the binary rounds leave goes to the contact solve, and no step
    # leaves an overlap above the tolerance (the solve's own count, and every dumped frame)
    assert s["tolerance_missed"] == 0, s["tolerance_missed"]
    assert found["overlap_max"] <= overlap + ROUND_OFF, found["overlap_max"]
    assert found["bed_energy_gain_max"] <= ENERGY_ROUND_OFF
    if "collisions" in found:
        assert found["collision_energy_gain_max"] <= ENERGY_ROUND_OFF
    assert s["rounds_mean"] <= rounds_cap
    assert s["contacts_per_step_max_mean"] <= 10
    assert abs(found["pdf_integral"] - 1) < 0.01
    assert found["wall_pdf_integrals"] and all(abs(v - 1) < 0.01
                                               for v in found["wall_pdf_integrals"])


@pytest.mark.parametrize("dt_factor", [1, 4, 8])
def test_sheet_flow_tau_1_up_to_8x_the_eq7_step(tmp_path, dt_factor):
    # 400 grains in 100 d: far denser than the MPM rate's control volume; created at random,
    # overlapping each other; default collision settings (binary rounds, then the contact solve)
    found = run_case(tmp_path, 400, bl_run=5, ustar=USTAR_TAU1, dt_factor=dt_factor)
    assert found["summary"]["taustar"] == pytest.approx(1.0, rel=1e-3)
    assert found["collisions"] > 10000
    assert_stable(found)


def test_sheet_flow_tau_1_5_at_8x_the_eq7_step(tmp_path):
    found = run_case(tmp_path, 300, bl_run=5, ustar=USTAR_TAU15, dt_factor=8)
    assert found["summary"]["taustar"] == pytest.approx(1.5, rel=1e-3)
    assert_stable(found)


def write_data(path, run, positions, length):
    """A data file of grains at rest at `positions`, box up to the run's water depth."""
    placed = [(x, y, 0.0, 0.0) for x, y in positions]
    write_stage_data(path, model.case(run), placed, length, "BEDLOAD hard case")


def test_cluster_of_touching_grains_on_the_bed(tmp_path):
    # three layers of a hexagonal pile: the first in the pockets of the regular bed, every
    # grain exactly touching its neighbours, in the flow of run 1
    pocket = D * math.sqrt(3) / 2
    positions = []
    for layer in range(3):
        for k in range(40):
            positions.append((k * D + layer * D / 2 + 10.0, pocket * (layer + 1)))
    data = tmp_path / "pile.data"
    write_data(data, 1, positions, 50.0)
    found = run_case(tmp_path, len(positions), bl_run=1, init=data, length=100)
    assert_stable(found)


def test_grains_at_rest_stay_on_the_bed(tmp_path):
    # u* = 4 cm/s (tau* = 0.02, below the threshold of motion): grains settle and rest
    found = run_case(tmp_path, 100, bl_run=1, ustar=4.0, length=200)
    assert_stable(found)
    s = found["summary"]
    assert s["resting"] >= 0.8 * 100
    last = list(DumpFile(RunLayout(tmp_path).dump))[-1]
    assert np.all(last["y"] < 1.2 * D)     # on the bed: centres below 1.2 d
    # resting grains are on the bed surface (they slide along it without friction: no
    # rotation in the model): within 2e-3 d of touching a bed grain (measured: at most
    # 1e-4 d with binary collisions only; 1.4e-3 d with the contact solve, which moves a
    # grain pressed by a resting neighbour by its velocity change times the step, about
    # g' dt^2 = 1.3e-3 d here, before the bed places it again in the next step)
    resting = last["f_bed[1]"] == 2
    bed = BedRow.regular(s["length"], D)
    gap = bed.nearest_distance(last["x"][resting], last["y"][resting]) / D - 1
    assert np.all(gap >= -ROUND_OFF) and np.all(gap < 2e-3), gap
    # sliding along the bed: vertical speed below the horizontal one, up to what one step of
    # the weight gives (resting neighbours push each other through the contact solve)
    assert np.all(np.abs(last["vy"][resting]) < np.abs(last["vx"][resting]) + 980 * s["dt"])


def test_grains_created_overlapping_each_other_and_the_bed(tmp_path):
    rng = np.random.default_rng(7)
    positions = []
    for k in range(30):
        x = 2.0 + 1.5 * k
        positions.append((x, 1.5))
        positions.append((x + 0.2 * D, 1.5 + 0.1 * D))           # 78% overlap
    for k in range(20):
        positions.append((60.0 + 1.1 * k + 0.1 * rng.random(), 0.3 * D))   # inside the bed
    data = tmp_path / "overlapping.data"
    write_data(data, 3, positions, 100.0)
    found = run_case(tmp_path, len(positions), bl_run=3, init=data, length=200)
    assert_stable(found)


def test_stiff_drag_response_time_a_hundredth_of_the_step(tmp_path):
    nu = 6000.0     # cm^2/s: the Stokes response time M / (3 pi rho nu d) is 0.01 dt
    found = run_case(tmp_path, 100, bl_run=3, nu=nu)
    s = found["summary"]
    mass = DENSITY * math.pi / 6 * D ** 3
    inertia = mass + CM * RHO * math.pi / 6 * D ** 3
    response = inertia / (0.5 * RHO * math.pi / 4 * D ** 2 * C_RE * nu / D)
    assert response <= 0.01 * s["dt"] * 1.0001, (response, s["dt"])
    assert_stable(found)


def test_grains_faster_than_one_diameter_per_step(tmp_path):
    # grains pressed together against the bed collide again and again: before the contact
    # solve this case needed 3000 rounds (at 100, 1-2% of the steps ran out of them)
    found = run_case(tmp_path, 300, bl_run=5, dt_factor=8)
    s = found["summary"]
    frames = list(DumpFile(RunLayout(tmp_path).dump))
    fastest = max(float(np.hypot(f["vx"], f["vy"]).max()) for f in frames)
    assert fastest * s["dt"] > 1.2 * D, fastest * s["dt"] / D
    assert_stable(found)


def test_long_run_over_a_million_particle_steps(tmp_path):
    found = run_case(tmp_path, 200, bl_run=3, blocks=4, block=1.0, spinup=1.0,
                     dump_time=0.1)
    s = found["summary"]
    particle_steps = s["grains"] * (s["steps"] + s["steps"] / 4)   # with the spin-up block
    assert particle_steps > 1e6
    assert_stable(found)
