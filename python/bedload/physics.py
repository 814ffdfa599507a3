"""The physics that Python needs, in one place: the closed forms of doc/model.md, the
log law of fix bedload/drag, the bed geometry and the rest threshold of fix bedload/wall,
and the convergence measures of fix bedload/converge. Each follows a C++ kernel of
src/USER-BEDLOAD, named in its docstring; tests/python/test_physics.py checks every one
against that kernel through libbedload.so (bedload._library.kernels), so this is a
statement of what the styles do, not a second model. CGS units where a unit is stated.

Functions take numbers or numpy arrays (the result then has their shape).

  log_law_velocity    U(y) of `flow log ustar kappa ks datum` (bedload_kernels.h)
  submerged_gravity   g' = g (s - 1)/(s + C_M) (bedload_contact.h)
  rest_speed          the wall's `rest auto` threshold sqrt(2 g' 0.01 d) (bedload_contact.h)
  BedPlane, BedRow    the flat bed and the periodic row of bed grains (bedload_bed.h)
  pdf_l1_change, weighted_profile_change   fix bedload/converge (bedload_convergence.h)
  shields_number, eq7_time_step, mpm_rate, wong_parker_rate, rate_scale   doc/model.md
"""

import math

import numpy as np

A3 = math.pi / 6.0    # volume shape factor of a sphere
REST_LIFT = 0.01      # rest auto: a rebound that would lift the grain by 1% of d rests


# -- the mean flow (fix bedload/drag, flow log) ---------------------------------------------

def log_law_velocity(y, ustar, kappa, ks, datum=0.0):
    """U(y) = (u*/kappa) ln(30 (y - datum) / k_s) above y - datum = k_s/30, 0 below (cm/s);
    y is the height above the bed plane, as the styles measure it (bedload_kernels.h,
    log_law_velocity)."""
    above = np.asarray(y, dtype=float) - datum
    with np.errstate(divide="ignore", invalid="ignore"):
        u = ustar / kappa * np.log(30.0 * above / ks)
    return np.where(above * 30.0 <= ks, 0.0, u)


# -- grains in still water -------------------------------------------------------------------

def submerged_gravity(g, s, cm):
    """g' = g (s - 1) / (s + C_M): the submerged weight over the inertial mass with added
    mass C_M (s = sigma/rho; bedload_contact.h, submerged_gravity)."""
    return g * (s - 1.0) / (s + cm)


def rest_speed(g, s, cm, d):
    """fix bedload/wall's `rest auto` threshold: the normal rebound speed that would lift a
    grain by REST_LIFT d against its submerged weight, sqrt(2 g' 0.01 d) (cm/s; 0 without
    weight; bedload_contact.h, hop_rest_speed)."""
    g_eff = submerged_gravity(g, s, cm)
    return np.sqrt(2.0 * np.maximum(g_eff, 0.0) * REST_LIFT * d)


# -- closed forms of doc/model.md, section 5 -------------------------------------------------

def shields_number(ustar, s, g, d):
    """tau* = u*^2 / ((s - 1) g d)."""
    return ustar ** 2 / ((s - 1.0) * g * d)


def eq7_time_step(taustar, d, ustar):
    """Eq. 7: u* dt / d = 3.17e-2 (1 - 2.09 tau* + 2.03 tau*^2) (s)."""
    return 3.17e-2 * (1.0 - 2.09 * taustar + 2.03 * taustar * taustar) * d / ustar


def rate_scale(s, g, d):
    """sqrt((s - 1) g d^3), the transport rate of q* = 1 (cm^2/s)."""
    return math.sqrt((s - 1.0) * g * d ** 3)


def mpm_rate(taustar, s, g, d):
    """Meyer-Peter & Mueller: q_B = 8 (tau* - 0.047)^1.5 sqrt((s-1) g d^3) (cm^2/s)."""
    return 8.0 * max(taustar - 0.047, 0.0) ** 1.5 * rate_scale(s, g, d)


def wong_parker_rate(taustar, s, g, d):
    """Wong & Parker (2006): q_B = 3.97 (tau* - 0.0495)^1.5 sqrt((s-1) g d^3) (cm^2/s)."""
    return 3.97 * max(taustar - 0.0495, 0.0) ** 1.5 * rate_scale(s, g, d)


# -- convergence (fix bedload/converge) --------------------------------------------------------

def pdf_l1_change(a, b):
    """sum_j |a_j / sum(a) - b_j / sum(b)|: 0 for equal shapes, 2 for disjoint ones; 0 for
    two empty histograms, 2 for one empty (bedload_convergence.h, pdf_l1_change)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    sum_a, sum_b = a.sum(), b.sum()
    if sum_a <= 0.0 and sum_b <= 0.0:
        return 0.0
    if sum_a <= 0.0 or sum_b <= 0.0:
        return 2.0
    return float(np.abs(a / sum_a - b / sum_b).sum())


def weighted_profile_change(u_new, u_old, weight):
    """sum_j w_j |u_j - u'_j| / sum_j w_j |u_j| over the bins with weight (u_p(y) weighted by
    p(y)); 0 without change, infinity when u is 0 wherever it has weight and changed
    (bedload_convergence.h, weighted_profile_change)."""
    u_new, u_old, weight = (np.asarray(v, dtype=float) for v in (u_new, u_old, weight))
    used = weight > 0.0
    change = float(np.sum(weight[used] * np.abs(u_new[used] - u_old[used])))
    scale = float(np.sum(weight[used] * np.abs(u_new[used])))
    if change == 0.0:
        return 0.0
    return change / scale if scale > 0.0 else math.inf


# -- the bed of fix bedload/wall (bedload_bed.h) -----------------------------------------------
#   BedRow    a periodic row of bed grains of diameter d along x: centre k at
#             x = origin + k d, y = plane + heights[k mod n] (regular bed: every height 0;
#             random bed: the heights the fix writes with `bedfile`, read_bedfile, so that
#             Python does not repeat its random numbers); origin = the box's xlo + d/2;
#   BedPlane  the flat bed: the plane y = plane.
# The fix spaces its bed grains L/n apart (L the periodic length, n = L/d rounded), equal to
# d within rounding (exactly d where L is a whole number of diameters in binary, as for
# d = 0.5 cm); these classes use d.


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
