"""Frictional grains in numbers (issue 24), the long runs, marked validation
(`./bedload.sh validate`): a heap of 5004 grains poured onto a fixed rough bottom stands at
its angle of repose with mu = 0.4; with mu = 0 it spreads to the flank and the radius of
the same pour with LAMMPS's pair granular; a 10-layer bed of 4693 grains on a fixed rough
bottom stays at rest. Ten to twenty minutes each on 2 ranks."""

import math

import numpy as np
import pytest

from bedload import runner
from bedload.readers import DumpFile

# up to an hour each on this machine: the suite's 10-minute limit is for the standard tests
pytestmark = [pytest.mark.validation, pytest.mark.timeout(3600)]

D = 0.5
REPOSE_DEGREES = (20.0, 26.0)    # spheres with mu = 0.4, no rolling resistance (20-24 measured)
# the mu = 0 heap against pair granular's (both about 11 degrees and 24.5 d from 3 s on:
# frictionless spheres jam on the rough bottom, doc/performance.md)
SOFT_DEGREES = 1.5               # flank angle, mean over 3-5 s, from the soft run's
SOFT_RADIUS_RTOL = 0.03          # heap radius at 5 s
FLAT_DEGREES = 15.0              # and well below the mu = 0.4 heap's
SOFT_STEP = 2.7e-5               # s: pair granular at the rigid-limit stiffness
KE_FRACTION = 1e-8               # kinetic energy at the end over its peak
CREEP_FRACTION = 1e-6            # largest displacement over the last steps, fraction of d
OVERLAP = 0.01                   # pair bedload/restitution's tolerance (fraction of r_i + r_j)

HEAP = """# {count} grains poured from a narrow column onto a fixed rough bottom in still water
units cgs
dimension 3
boundary p f p
atom_style sphere
atom_modify map array
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
neighbor 0.25 bin
processors * 1 *
region box block 0 30 -1 90 0 30
create_box 2 box
# bottom: 60 x 60 frozen grains about a square grid of spacing d, moved by up to d/5 along
# x and z and with heights uniform in +-d/2, so that the grains above do not stack on the
# grid's square pockets (frictionless spheres stand in such a crystal, as cannonballs do)
lattice sc 0.5 origin 0.5 0.5 0.5
region bottom block 0 30 0 0.5 0 30 units box
create_atoms 2 region bottom
group bottom type 2
variable xb atom x+0.2*(random(0,1,5)-0.5)
variable yb atom 0.25+0.5*(random(0,1,7)-0.5)
variable zb atom z+0.2*(random(0,1,9)-0.5)
set group bottom diameter 0.5 density 2.65
set group bottom x v_xb y v_yb z v_zb
# the source: a column of 6 x 6 grains 1.1 d apart, 139 layers, above the middle
lattice sc 0.55 origin 0.5 0.5 0.5
region column block 13.35 16.65 2.0 78.5 13.35 16.65 units box
create_atoms 1 region column
group grains type 1
set group grains diameter 0.5 density 2.65
pair_style bedload/restitution frozen bottom
pair_coeff * * walton 0.5 {mu} 0.0
# the water's drag, and its torque on the spins
fix drag grains bedload/drag fluid 1.0 0.01 drag linear 0.4 24 addedmass 0.5 weight 981 0 -1 0 spin stokes
compute p all pair bedload/restitution
compute ke grains ke
thermo_style custom step time atoms c_p[6] c_p[7] c_p[11] c_p[12] c_p[9] c_ke
thermo_modify format float %.10g
thermo 50
timestep 1e-3
# positions every 1000 steps
dump at grains custom 1000 heap.*.dump id x y z
dump_modify at sort id format float %.17g
run {steps}
"""


def thermo(out):
    rows, names = [], None
    for line in out.splitlines():
        words = line.split()
        if words[:2] == ["Step", "Time"]:
            names = words
            continue
        if names and len(words) == len(names):
            try:
                rows.append([float(w) for w in words])
            except ValueError:
                pass
    return names, np.array(rows)


def repose_angle(x, y, z, centre=15.0, bottom=0.25):
    """The heap's flank angle (degrees): the upper envelope of the grains' heights against
    their distance from the axis, in bins of d, fitted by a line where it is between 20%
    and 80% of the heap's height (the rounded top, where the column lands, and the toe
    left out); and the heap's radius (99% of the grains within)."""
    r = np.hypot(x - centre, z - centre)
    radius = np.quantile(r, 0.99)
    edges = np.arange(0.0, r.max() + D, D)
    top = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (r >= lo) & (r < hi)
        if inside.sum() >= 3:
            top.append((0.5 * (lo + hi), y[inside].max() - bottom))
    top = np.array(top)
    height = top[:, 1].max()
    flank = (top[:, 1] > 0.2 * height) & (top[:, 1] < 0.8 * height)
    slope = np.polyfit(top[flank, 0], top[flank, 1], 1)[0]
    return math.degrees(math.atan(-slope)), radius


def run_heap(tmp_path, mu, steps=5000):
    path = tmp_path / "in.heap"
    path.write_text(HEAP.format(count=5004, mu=mu, steps=steps))
    return runner.run("lmp_bedload", path, nprocs=2, timeout=3600).stdout


def positions(frame):
    return np.column_stack([frame[c] for c in ("x", "y", "z")])


def unwrapped(frame):
    return np.column_stack([frame[c] for c in ("xu", "yu", "zu")])


def soft_heap(steps_hard):
    """The mu = 0 pour with LAMMPS's pair granular (hooke at K_n = 1e4 P_max d, damping for
    e_n = 0.5, frictionless) at 2.7e-5 s, the bottom's grains not integrated, dumps every
    simulated second as the hard run's."""
    per_second = round(1.0 / SOFT_STEP)
    text = HEAP.format(count=5004, mu=0.0, steps=steps_hard)
    for old, new in (
            ("pair_style bedload/restitution frozen bottom\npair_coeff * * walton 0.5 0.0 0.0\n",
             "pair_style granular\npair_coeff * * hooke 2.35e7 609 tangential linear_history "
             "1.175e7 0.0 0.0 damping velocity\nneigh_modify exclude type 2 2\n"),
            ("compute p all pair bedload/restitution\n", ""),
            ("c_p[6] c_p[7] c_p[11] c_p[12] c_p[9] c_ke", "c_ke"),
            ("thermo 50", f"thermo {per_second // 20}"),
            ("timestep 1e-3", f"timestep {SOFT_STEP}"),
            ("custom 1000 heap", f"custom {per_second} heap"),
            (f"run {steps_hard}", f"run {per_second * steps_hard // 1000}")):
        assert old in text
        text = text.replace(old, new)
    return text, per_second


def test_frictionless_heap_as_soft_contact(tmp_path):
    """mu = 0: the heap spreads to the soft-contact heap's flank and radius (5 s, the walton
    law at a budget of 20 sweeps a step over the colours)."""
    hard, soft = tmp_path / "hard", tmp_path / "soft"
    hard.mkdir()
    soft.mkdir()
    steps = 5000
    text = HEAP.format(count=5004, mu=0.0, steps=steps).replace(
        "frozen bottom\n", "frozen bottom sweeps colours iterations 20\n")
    (hard / "in.heap").write_text(text)
    out = runner.run("lmp_bedload", hard / "in.heap", nprocs=2, timeout=3600).stdout
    names, rows = thermo(out)
    text, per_second = soft_heap(steps)
    (soft / "in.heap").write_text(text)
    runner.run("lmp_bedload", soft / "in.heap", nprocs=2, timeout=3600)
    angles = {}
    for name, folder, every in (("hard", hard, 1000), ("soft", soft, per_second)):
        found = [repose_angle(*(DumpFile(folder / f"heap.{every * k}.dump")[-1][c]
                                for c in ("x", "y", "z"))) for k in (3, 4, 5)]
        angles[name] = (np.mean([a for a, _ in found]), found[-1][1])
    print(f"mu 0 heap, flank over 3-5 s and radius at 5 s: hard {angles['hard'][0]:.2f} deg "
          f"{angles['hard'][1] / D:.2f} d, soft {angles['soft'][0]:.2f} deg "
          f"{angles['soft'][1] / D:.2f} d")
    assert abs(angles["hard"][0] - angles["soft"][0]) < SOFT_DEGREES
    assert abs(angles["hard"][1] / angles["soft"][1] - 1.0) < SOFT_RADIUS_RTOL
    assert angles["hard"][0] < FLAT_DEGREES
    assert rows[:, names.index("c_p[9]")].max() <= OVERLAP * (1 + 1e-9)


def test_heap(tmp_path):
    """mu = 0.4: the heap stands at its angle of repose and rests."""
    mu, steps = 0.4, 5000
    out = run_heap(tmp_path, mu, steps)
    names, rows = thermo(out)
    ke = rows[:, names.index("c_ke")]
    final = DumpFile(tmp_path / f"heap.{steps}.dump")[-1]
    before = DumpFile(tmp_path / f"heap.{steps - 1000}.dump")[-1]    # the last second
    x, y, z = (final[c] for c in ("x", "y", "z"))
    angle, radius = repose_angle(x, y, z)
    print(f"mu {mu}: angle {angle:.2f} deg, radius {radius / D:.1f} d, KE end/peak "
          f"{ke[-1] / ke.max():.3g}, worst overlap {rows[:, names.index('c_p[9]')].max():.4f}")
    assert REPOSE_DEGREES[0] <= angle <= REPOSE_DEGREES[1]
    assert ke[-1] < KE_FRACTION * ke.max()
    moved = np.max(np.abs(positions(final) - positions(before)))
    print(f"moved in the last second: {moved / D:.3g} d")
    assert moved < CREEP_FRACTION * D
    assert rows[:, names.index("c_p[9]")].max() <= OVERLAP * (1 + 1e-9)


BED = """# a 10-layer bed on a fixed rough bottom, the 20 d x 20 d periodic cell of Maurin et al.
# 2016's 3d case: 20 x 20 bottom grains on a square grid of spacing d, centres uniform
# within +-d/2 of the reference; the mobile grains settle from a lattice, then rest
units cgs
dimension 3
boundary p f p
atom_style sphere
atom_modify map array
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
neighbor 0.25 bin
processors * 1 *
region box block 0 10 -1 12 0 10
create_box 2 box
lattice sc 0.5 origin 0.5 0.5 0.5
region bottom block 0 10 0 0.5 0 10 units box
create_atoms 2 region bottom
group bottom type 2
variable yb atom 0.25+0.5*(random(0,1,11)-0.5)
set group bottom diameter 0.5 density 2.65
set group bottom y v_yb
lattice sc 0.525 origin 0.5 0.5 0.5
region layers block 0 10 1.0 7.9 0 10 units box
create_atoms 1 region layers
group grains type 1
set group grains diameter 0.5 density 2.65
pair_style bedload/restitution frozen bottom
pair_coeff * * walton 0.5 0.4 0.0
compute p all pair bedload/restitution
compute ke grains ke
thermo_style custom step time atoms c_p[6] c_p[7] c_p[11] c_p[12] c_p[9] c_ke
thermo_modify format float %.10g
thermo 50
timestep 1e-3
dump at grains custom 1000 bed.*.dump id xu yu zu
dump_modify at sort id format float %.17g
# settling in a fluid ten times as viscous as water: with point contacts a grain held by
# two contacts swings on them as an undamped pendulum (fix bedload/drag's doc page,
# "Rotation"); the fluid's torque (spin stokes) damps it, here at 9/s
fix drag grains bedload/drag fluid 1.0 0.1 drag linear 0.4 24 addedmass 0.5 weight 981 0 -1 0 spin stokes
run {settle}
# at rest in water: the warm starts carry on from the settling run
unfix drag
fix drag grains bedload/drag fluid 1.0 0.01 drag linear 0.4 24 addedmass 0.5 weight 981 0 -1 0 spin stokes
run {rest}
"""


def test_ten_layer_bed_rests(tmp_path):
    """Settled for 5 s in a fluid ten times as viscous as water, then at rest in water for
    10 s: no creep, kinetic energy down to round-off of its peak, no step over the overlap
    tolerance."""
    path = tmp_path / "in.bed"
    settle, rest = 5000, 10000
    path.write_text(BED.format(settle=settle, rest=rest))
    out = runner.run("lmp_bedload", path, nprocs=2, timeout=3600).stdout
    names, rows = thermo(out)
    final = DumpFile(tmp_path / f"bed.{settle + rest}.dump")[-1]
    before = DumpFile(tmp_path / f"bed.{settle}.dump")[-1]
    assert len(final["xu"]) >= 4600
    moved = np.max(np.abs(unwrapped(final) - unwrapped(before)))
    ke = rows[:, names.index("c_ke")]
    sweeps = rows[:, names.index("c_p[7]")]
    print(f"bed: {len(final['xu'])} grains, moved {moved / D:.3g} d in 10 s, KE end/peak "
          f"{ke[-1] / ke.max():.3g}, sweeps at rest {sweeps[-5:]}")
    assert moved < CREEP_FRACTION * D
    assert ke[-1] < KE_FRACTION * ke.max()
    assert rows[:, names.index("c_p[9]")].max() <= OVERLAP * (1 + 1e-9)
