"""LAMMPS data files of spherical grains (atom_style sphere, one atom type): the one writer
of the pipeline's stage 2 start (bedload.pipeline.write_data) and of the tests' scenes.

    write_spheres("grains.data", "my grains", ((0, 20.0), (0, 10.0), (-0.25, 0.25)),
                  positions, diameter=0.5, density=2.6, velocities=velocities)
"""

from pathlib import Path

import numpy as np


def _formatter(digits):
    """Text of a number: an integer as it is; a float with every digit (repr: it reads back
    exactly), or with `digits` significant digits."""
    def number(value):
        if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
            return str(int(value))
        value = float(value)
        return repr(value) if digits is None else f"{value:.{digits}g}"
    return number


def write_spheres(path, title, box, positions, diameter, density, velocities=None, ids=None,
                  digits=None):
    """Write a data file of len(positions) grains of one diameter and density.

    box: ((xlo, xhi), (ylo, yhi), (zlo, zhi)); positions: rows (x, y) (z = 0.0) or (x, y, z);
    velocities (optional Velocities section): rows (u, v) (w = 0.0) or (u, v, w), angular
    velocities 0; ids: the atom ids in the order of the rows (default 1, 2, ...); digits:
    significant digits of the floats (default all: they read back exactly)."""
    number = _formatter(digits)
    ids = range(1, len(positions) + 1) if ids is None else ids

    def row(values, width):
        values = list(values) + [0.0] * (width - len(values))
        return " ".join(number(v) for v in values)

    lines = [title, "", f"{len(positions)} atoms", "1 atom types", ""]
    lines += [f"{number(lo)} {number(hi)} {axis}lo {axis}hi" for (lo, hi), axis in zip(box, "xyz")]
    lines += ["", "Atoms # sphere", ""]
    lines += [f"{i} 1 {number(diameter)} {number(density)} {row(p, 3)}"
              for i, p in zip(ids, positions)]
    if velocities is not None:
        lines += ["", "Velocities", ""]
        lines += [f"{i} {row(v, 6)}" for i, v in zip(ids, velocities)]
    Path(path).write_text("\n".join(lines) + "\n")
    return path
