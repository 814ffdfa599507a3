"""The physical constants and closed forms of doc/model.md, for the pipeline and the report.

The numbers come from potentials/bedload_reference.cgs (the file the input scripts
include), so Python and LAMMPS read one source. CGS units throughout.
"""

import math
import re
from dataclasses import dataclass
from pathlib import Path

from . import paths

RUNS = (1, 2, 3, 4, 5)
A3 = math.pi / 6.0    # volume shape factor of a sphere


def read_reference(path=None):
    """The numeric `variable bl_* equal <number>` definitions of the reference file
    (default: potentials/bedload_reference.cgs of bedload.paths.root())."""
    path = paths.reference() if path is None else path
    values = {}
    pattern = re.compile(r"^variable\s+(bl_\w+)\s+equal\s+([-+0-9.eE]+)\s*(#.*)?$")
    for line in Path(path).read_text().splitlines():
        match = pattern.match(line.strip())
        if match:
            values[match.group(1)[3:]] = float(match.group(2))
    return values


@dataclass(frozen=True)
class Case:
    """One Table 1 run with the material of doc/model.md, section 5."""
    run: int
    d: float            # grain diameter (cm)
    s: float            # sigma/rho
    rho: float          # fluid density (g/cm^3)
    nu: float           # kinematic viscosity (cm^2/s)
    g: float            # gravity (cm/s^2)
    ustar: float        # shear velocity (cm/s), the input
    taustar: float      # Shields number as labelled in Table 1
    h: float            # water depth (cm)
    kappa: float
    ks: float           # roughness (cm)

    @property
    def taustar_computed(self):
        """u*^2 / ((s - 1) g d): 2.5-7.3 % above the table's label, run 2 the most
        (doc/model.md, section 5)."""
        return self.ustar ** 2 / ((self.s - 1.0) * self.g * self.d)

    @property
    def dt_eq7(self):
        """Eq. 7: u* dt / d = 3.17e-2 (1 - 2.09 tau* + 2.03 tau*^2), tau* the table's label."""
        t = self.taustar
        return 3.17e-2 * (1.0 - 2.09 * t + 2.03 * t * t) * self.d / self.ustar

    def flow_velocity(self, y):
        """Log law U(y) = (u*/kappa) ln(30 y / k_s) above k_s/30, 0 below (cm/s)."""
        import numpy as np
        y = np.asarray(y, dtype=float)
        arg = np.maximum(30.0 * y / self.ks, 1.0)
        return self.ustar / self.kappa * np.log(arg)

    def rate_scale(self):
        """sqrt((s - 1) g d^3), the transport rate of q* = 1 (cm^2/s)."""
        return math.sqrt((self.s - 1.0) * self.g * self.d ** 3)

    def mpm_rate(self, taustar=None):
        """Meyer-Peter & Mueller: q_B = 8 (tau* - 0.047)^1.5 sqrt((s-1) g d^3) (cm^2/s)."""
        t = self.taustar_computed if taustar is None else taustar
        return 8.0 * max(t - 0.047, 0.0) ** 1.5 * self.rate_scale()

    def wong_parker_rate(self, taustar=None):
        """Wong & Parker (2006): q_B = 3.97 (tau* - 0.0495)^1.5 sqrt((s-1) g d^3) (cm^2/s)."""
        t = self.taustar_computed if taustar is None else taustar
        return 3.97 * max(t - 0.0495, 0.0) ** 1.5 * self.rate_scale()

    def grains_per_area(self, u_mean):
        """n = q_B / (A3 d^3 u_p): grains per unit bed area for the MPM rate (1/cm^2)."""
        return self.mpm_rate() / (A3 * self.d ** 3 * u_mean)

    def transport_rate(self, u_sum_mean, length, width=None):
        """q_B = A3 d^3 sum(u) / (L W) from the time mean of the summed grain velocity."""
        width = self.d if width is None else width
        return A3 * self.d ** 3 * u_sum_mean / (length * width)


def case(run, reference=None):
    if run not in RUNS:
        raise ValueError(f"Table 1 has runs {RUNS}, not {run!r}")
    ref = read_reference() if reference is None else reference
    return Case(run=run, d=ref["d"], s=ref["sigma_rel"], rho=ref["rho"], nu=ref["nu"],
                g=ref["g"], ustar=ref[f"ustar_{run}"], taustar=ref[f"taustar_{run}"],
                h=ref[f"h_{run}"], kappa=ref["kappa"], ks=ref["d"])


def control_volume(case_, u_mean, target_grains, min_length_d=20):
    """(N, L): periodic length L (cm, whole grain diameters) and grain count N = n L W
    (W = d) closest to `target_grains` for the MPM rate carried at velocity u_mean."""
    n = case_.grains_per_area(u_mean)
    per_diameter = n * case_.d * case_.d    # grains per diameter of bed length in the slice
    length_d = max(min_length_d, int(round(target_grains / per_diameter)))
    grains = max(1, int(round(per_diameter * length_d)))
    return grains, length_d * case_.d
