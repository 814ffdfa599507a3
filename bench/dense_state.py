"""The state of a settled bed of equal spheres from one dump frame (bench/dense_landing.py):
the solid-fraction profile phi(y) with each sphere's volume split exactly between the
slabs it spans, the bulk solid fraction, the bed's height (where phi falls to half the
bulk value), and the largest overlap of any two grains.

Usage as a module: from dense_state import bed_state, dump_bed_state; or
       PYTHONPATH=python /usr/bin/python3 bench/dense_state.py DUMP [--diameter 0.5]
"""

import argparse
import math

import numpy as np


def cap_volume(h, r):
    """Volume of a sphere of radius r below the height h over its lowest point (0 <= h <= 2r)."""
    h = np.clip(h, 0.0, 2.0 * r)
    return math.pi * h * h * (3.0 * r - h) / 3.0


def solid_fraction_profile(y, r, area, y_low, y_high, slab):
    """phi per slab of thickness `slab` from y_low to y_high: each sphere's volume in each
    slab (spherical caps), over the slab's volume. Returns (slab centres, phi)."""
    edges = np.arange(y_low, y_high + 0.5 * slab, slab)
    bottoms = y - r
    # cumulative volume below each edge, per sphere: (spheres, edges)
    below = cap_volume(edges[None, :] - bottoms[:, None], r)
    volume = np.diff(below, axis=1).sum(axis=0)
    return 0.5 * (edges[1:] + edges[:-1]), volume / (area * slab)


def bed_state(x, y, z, diameter, box, floor=0.0, slab_fraction=0.02):
    """The bed's bulk solid fraction, height and profile; box is ((xlo, xhi), (ylo, yhi),
    (zlo, zhi)), periodic in x and z. Bulk: the mean phi from one diameter above the floor
    to 1.5 diameters below the height; the height: the highest level where phi falls
    through half the bulk value, interpolated linearly between slab centres (found twice,
    the second time with the bulk from the first)."""
    r = 0.5 * diameter
    area = (box[0][1] - box[0][0]) * (box[2][1] - box[2][0])
    centres, phi = solid_fraction_profile(np.asarray(y), r, area, floor, float(np.max(y)) + r,
                                          slab_fraction * diameter)
    top = float(np.max(y)) + r
    low, high = floor + diameter, top - 2.0 * diameter
    height = top
    for _ in range(2):
        inside = (centres >= low) & (centres <= high)
        bulk = float(phi[inside].mean()) if inside.any() else float(phi.max())
        above = np.nonzero(phi >= 0.5 * bulk)[0][-1]
        height = float(centres[-1])
        if above + 1 < len(phi):
            # phi falls from above half the bulk at `above` to below it at the next slab
            p0, p1 = phi[above], phi[above + 1]
            height = float(centres[above] + (p0 - 0.5 * bulk) / (p0 - p1) *
                           (centres[above + 1] - centres[above]))
        high = height - 1.5 * diameter
    return {"solid_fraction": bulk, "height": height - floor, "overlap": worst_overlap(
        np.column_stack([x, y, z]), diameter, box)}


def worst_overlap(points, diameter, box):
    """The largest overlap of two grains, a fraction of the diameter (periodic in x and z)."""
    from scipy.spatial import cKDTree
    lengths = [box[0][1] - box[0][0], box[1][1] - box[1][0] + 4 * diameter,
               box[2][1] - box[2][0]]
    shifted = points - np.array([box[0][0], box[1][0] - 2 * diameter, box[2][0]])
    shifted[:, 0] %= lengths[0]
    shifted[:, 2] %= lengths[2]
    tree = cKDTree(shifted, boxsize=lengths)
    pairs = tree.query_pairs(diameter, output_type="ndarray")
    if len(pairs) == 0:
        return 0.0
    gap = shifted[pairs[:, 0]] - shifted[pairs[:, 1]]
    for axis in (0, 2):
        gap[:, axis] -= lengths[axis] * np.round(gap[:, axis] / lengths[axis])
    return float(max(0.0, (diameter - np.linalg.norm(gap, axis=1).min()) / diameter))


def dump_bed_state(dump, diameter, floor=0.0, grain_type=None):
    """bed_state of a dump's last frame (x, y, z and the box), of the atoms of `grain_type`
    only where one is given (a type column needed then)."""
    from bedload.readers import DumpFile
    frame = DumpFile(dump)[-1]
    chosen = slice(None) if grain_type is None else frame["type"] == grain_type
    x, y, z = (frame[c][chosen] for c in ("x", "y", "z"))
    box = tuple(tuple(row) for row in frame.box)
    return bed_state(x, y, z, diameter, box, floor=floor)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dump")
    parser.add_argument("--diameter", type=float, default=0.5)
    args = parser.parse_args()
    print(dump_bed_state(args.dump, args.diameter))


if __name__ == "__main__":
    main()
