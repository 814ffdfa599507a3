"""Invariants of a BEDLOAD run over the regular bed, read from the files
examples/bedload/in.bedload writes (bedload.layout.RunLayout): finite outputs, no grain in
the bed or in another beyond the overlap tolerance, no kinetic energy gained at a bed
contact or a collision, normalised PDFs. Shared by the hard-case tests
(tests/python/test_hard_cases.py) and bench/contact_solve.py."""

import math

import numpy as np

from . import readers, stats
from .layout import RunLayout, either
from .physics import BedRow
from .readers import DumpFile, read_wall_events


def nearest_pair_distance(x, y, length, diameter):
    """Smallest centre distance between two grains of one frame (periodic in x)."""
    order = np.argsort(x)
    x, y = x[order], y[order]
    best = np.inf
    n = x.size
    # grains within one diameter in x of each other: sort and look ahead (wrapping)
    xx = np.concatenate([x, x + length])
    yy = np.concatenate([y, y])
    for shift in range(1, min(n, 64)):
        dx = xx[shift:shift + n] - x
        dy = yy[shift:shift + n] - y
        close = dx < 2 * diameter
        if not close.any():
            break
        best = min(best, float(np.hypot(dx[close], dy[close]).min()))
    return best


def invariants(folder, grains, diameter):
    """Everything the hard-case tests assert, measured: dict of numbers (`diameter`: of the
    grains and the bed grains, cm)."""
    D = diameter
    out = {}
    files = RunLayout(folder)
    summary = readers.read_summary(files.summary)
    out["summary_finite"] = all(math.isfinite(v) for v in summary.values()
                                if isinstance(v, float))
    out["summary"] = summary
    frames = list(DumpFile(files.dump))
    length = frames[0].box[0, 1] - frames[0].box[0, 0]
    bed = BedRow.regular(length, D)
    out["frames"] = len(frames)
    out["counts"] = sorted({f.natoms for f in frames})
    out["dump_finite"] = all(np.all(np.isfinite(f.data)) for f in frames)
    out["bed_gap_min"] = min(float((bed.nearest_distance(f["x"], f["y"]) / D - 1).min())
                             for f in frames)
    out["overlap_max"] = max(1 - nearest_pair_distance(f["x"], f["y"], length, D) / D
                             for f in frames)
    contacts, _ = read_wall_events(either(files.wall_events))
    ke_in = contacts["u_in"] ** 2 + contacts["v_in"] ** 2
    ke_out = contacts["u_out"] ** 2 + contacts["v_out"] ** 2
    out["bed_energy_gain_max"] = float(np.max((ke_out - ke_in) / np.maximum(ke_in, 1e-300))) \
        if ke_in.size else -1.0
    coll = either(files.collision_events)
    if coll.exists():
        ev = readers.read_collision_events(coll)
        before = sum(ev[k] ** 2 for k in ("ua", "va", "wa", "ub", "vb", "wb"))
        after = sum(ev[k] ** 2 for k in ("ua_after", "va_after", "wa_after", "ub_after",
                                         "vb_after", "wb_after"))
        out["collisions"] = int(before.size)
        out["collision_energy_gain_max"] = float(np.max((after - before) /
                                                        np.maximum(before, 1e-300))) \
            if before.size else -1.0
    wall = stats.online_wall_pdfs(files.wall_hist)
    out["wall_pdf_integrals"] = [wall[q].integral() for q in stats.WALL_QUANTITIES
                                 if np.any(wall[q].density > 0)]
    out["pdf_integral"] = stats.online_profile(files.profile).integral()
    out["grains"] = grains
    return out
