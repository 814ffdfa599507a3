"""Stage 2's start (doc/model.md, section 4): the grains placed by the single stage's p(y)
clear of each other and of the case's bed, and the data file LAMMPS reads them from.

    bed = bed_of(case, length, folder)                # the bed the grains must clear
    placed = place_grains(profile, case, grains, length, seed, bed=bed)
    write_data(folder / "init.data", case, placed, length, "title")

The bed geometry is bedload.physics's; a random bed's heights come from fix bedload/wall
itself (a LAMMPS run of 0 steps writing its bedfile), so that Python does not repeat its
random numbers.
"""

from pathlib import Path

import numpy as np

from . import datafile, runner
from .layout import RunLayout
from .physics import BedPlane, BedRow
from .readers import read_bedfile


def place_grains(profile, case, grains, length, seed, bed=None):
    """(x, y, u, v) of `grains` grains: heights drawn from p(y), x uniform over the periodic
    length, no grain overlapping another or the bed; velocities the single stage's mean
    u_p(y), v_p(y) in the grain's bin. The bed (bedload.physics) is the case's, as bed_of gives
    it; by default the regular bed or the flat one of the case's style (a random bed's
    heights come from bed_of)."""
    rng = np.random.default_rng(seed)
    d = case.d
    if bed is None:
        if case.bed == "random":
            raise ValueError("a random bed needs its bed grain heights (bed_of)")
        bed = BedPlane() if case.bed == "flat" else BedRow.regular(length, d)
    edges = profile.edges
    weights = profile.pdf * np.diff(edges)
    if weights.sum() <= 0:
        raise ValueError("the single stage has an empty p(y): no grain to place by")
    cdf = np.cumsum(weights) / weights.sum()
    cells = {}
    ncell = max(1, int(length // d))
    placed = []

    def free(x, y):
        if bed.overlaps(x, y, d / 2):
            return False
        cx, cy = int(x // d) % ncell, int(y // d)
        for i in (cx - 1, cx, cx + 1):
            for j in (cy - 1, cy, cy + 1):
                for (px, py) in cells.get((i % ncell, j), ()):
                    dx = (x - px + length / 2) % length - length / 2
                    if dx * dx + (y - py) ** 2 < d * d * (1 + 1e-9):
                        return False
        return True

    for _ in range(grains):
        for _attempt in range(100000):
            b = min(int(np.searchsorted(cdf, rng.random(), side="right")), cdf.size - 1)
            y = edges[b] + rng.random() * (edges[b + 1] - edges[b])
            x = rng.random() * length
            if free(x, y):
                break
        else:
            raise RuntimeError(f"could not place grain {len(placed) + 1} of {grains} without "
                               f"overlap in a length of {length} cm")
        cells.setdefault((int(x // d) % ncell, int(y // d)), []).append((x, y))
        placed.append((x, y, profile.u[b], profile.v[b]))
    return np.array(placed)


BED_SCRIPT = """# the bed of stage 2 (bedload.placement.bed_of): fix bedload/wall writes it
units cgs
dimension 2
boundary p f p
atom_style sphere
region box block 0 {length!r} {low!r} {h!r} {zlo!r} {zhi!r}
create_box 1 box
fix bed all bedload/wall {bed} diameter {d!r} plane 0.0 restitution {e!r} {f!r} rest 0 &
    bedfile {bedfile}
run 0
"""


def bed_of(case, length, directory, runner_name="lmp_bedload"):
    """The case's bed (bedload.physics) over the periodic length `length`, as fix bedload/wall
    builds it in the stage's box: the flat one, the regular row, or a random row whose
    heights come from the fix itself (a run of 0 steps in `directory` writing its bedfile),
    so that Python does not repeat its random numbers."""
    if case.bed == "flat":
        return BedPlane()
    if case.bed == "regular":
        return BedRow.regular(length, case.d)
    where = RunLayout(Path(directory).resolve())
    where.bed_script.write_text(BED_SCRIPT.format(
        length=length, low=-case.d, h=case.h, zlo=-case.d / 2, zhi=case.d / 2, d=case.d,
        bed=f"random {case.bed_seed}", e=case.e, f=case.f, bedfile=where.bed_file))
    runner.run(runner_name, where.bed_script)
    _, _, heights, _ = read_bedfile(where.bed_file)
    return BedRow(case.d, heights)


def write_data(path, case, placed, length, title):
    """The data file of a stage 2 start: grains (x, y, u, v) of the case's diameter and
    density in its box (0 to `length`, the bed's depth d below y = 0 to the lid h)."""
    placed = np.asarray(placed, dtype=float).reshape(-1, 4)
    d = case.d
    box = ((0, length), (-d, case.h), (-d / 2, d / 2))
    datafile.write_spheres(path, f"LAMMPS data file: {title}", box, placed[:, :2], d,
                           case.s * case.rho, velocities=placed[:, 2:])
