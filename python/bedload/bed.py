"""The bed of fix bedload/wall in Python: the one copy of its geometry outside the C++ side,
for the pipeline (stage 2 places its grains clear of the bed) and the tests.

The truth is src/USER-BEDLOAD/bedload_bed.h, which these classes follow:
  BedRow    a periodic row of bed grains of diameter d along x: centre k at
            x = origin + k d, y = plane + heights[k mod n] (regular bed: every height 0;
            random bed: the heights the fix writes with `bedfile`, so that Python does not
            repeat its random numbers); origin = the box's xlo + d/2 by default;
  BedPlane  the flat bed: the plane y = plane.
The fix spaces its bed grains L/n apart (L the periodic length, n = L/d rounded), equal to
d within rounding (exactly d where L is a whole number of diameters in binary, as for
d = 0.5 cm); these classes use d.

Points may be numbers or numpy arrays (the result then has their shape).
"""

import numpy as np


class BedPlane:
    """The flat bed: the plane y = plane."""

    def __init__(self, plane=0.0):
        self.plane = plane

    def overlaps(self, x, y, radius):
        """Whether a grain of this radius centred at (x, y) reaches into the bed."""
        return np.asarray(y) - self.plane < radius

    def surface(self, x, radius):
        """Centre height of a grain of this radius resting on the plane at x."""
        return np.full(np.shape(x), self.plane + radius)


class BedRow:
    """A periodic row of bed grains of diameter `diameter` along x, centres at
    x = origin + k d, y = plane + heights[k mod n] (n = len(heights))."""

    def __init__(self, diameter, heights, origin=None, plane=0.0):
        self.diameter = diameter
        self.heights = np.asarray(heights, dtype=float)
        if self.heights.ndim != 1 or self.heights.size < 1:
            raise ValueError(f"bedload: a bed row needs one height or more, got "
                             f"{self.heights.shape}")
        self.origin = diameter / 2 if origin is None else origin
        self.plane = plane

    @classmethod
    def regular(cls, length, diameter, origin=None):
        """The regular bed over the periodic length `length`: L/d grains, every height 0."""
        count = int(round(length / diameter))
        if count < 1:
            raise ValueError(f"bedload: a periodic length of {length} holds no bed grain of "
                             f"diameter {diameter}")
        return cls(diameter, np.zeros(count), origin)

    @property
    def count(self):
        return self.heights.size

    @property
    def radius(self):
        return self.diameter / 2

    def centre(self, k):
        """(x, y) of bed grain k (any integer or integer array: the row is periodic)."""
        k = np.asarray(k)
        return self.origin + k * self.diameter, self.plane + self.heights[np.mod(k, self.count)]

    def _near(self, x, reach):
        """The bed grains within `reach` of x along x (at least the three nearest), for
        every point: their index k, the point's x offset from them and their centre height,
        each of shape (m,) + shape of x."""
        x = np.asarray(x, dtype=float)
        nearest = np.round((x - self.origin) / self.diameter)
        half = max(1, int(np.ceil(reach / self.diameter)))
        k = (nearest + np.arange(-half, half + 1).reshape((-1,) + (1,) * x.ndim)).astype(np.int64)
        dx = x - self.origin - k * self.diameter
        return k, dx, self.plane + self.heights[np.mod(k, self.count)]

    def overlaps(self, x, y, radius):
        """Whether a grain of this radius centred at (x, y) overlaps a bed grain (centres
        closer than radius + d/2)."""
        reach = radius + self.radius
        _, dx, centre_y = self._near(x, reach)
        dy = np.asarray(y) - centre_y
        return np.any(dx ** 2 + dy ** 2 < reach * reach, axis=0)

    def nearest_distance(self, x, y):
        """Distance from the points (x, y) to the nearest bed grain centre."""
        _, dx, centre_y = self._near(x, self.diameter)
        return np.hypot(dx, np.asarray(y) - centre_y).min(axis=0)

    def surface(self, x, radius):
        """Centre height of a grain of this radius touching the bed from above at x: the
        upper envelope of the circles of radius radius + d/2 around the bed grains."""
        reach = radius + self.radius
        _, dx, centre_y = self._near(x, reach)
        height = centre_y + np.sqrt(np.maximum(reach * reach - dx * dx, 0.0))
        return np.where(np.abs(dx) < reach, height, -np.inf).max(axis=0)
