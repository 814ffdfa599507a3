"""The flume case (`Case`): one set of material, fluid, flow and bed values, each checked
by its Field, a Table 1 run (`case(run)`) or any other (`make_case(values)`; case files:
bedload.cases). The closed forms a case's methods give are those of bedload.physics.

The numbers come from potentials/bedload_reference.cgs (the file the input scripts
include), so Python and LAMMPS read one source. CGS units throughout.
"""

import math
import re
from dataclasses import dataclass, fields
from pathlib import Path

from . import paths, physics
from .physics import A3

RUNS = (1, 2, 3, 4, 5)
BEDS = ("regular", "random", "flat")      # fix bedload/wall's bed styles
GRAIN_RESTITUTION = 0.8    # e_p = f_p of doc/model.md, section 3 (in.bedload's default too)


class CaseError(ValueError):
    """A case's value is missing, of the wrong kind or out of its range; the message names
    the field, the value and the valid range."""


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


# -- the fields of a case: one rule each -------------------------------------------------------

@dataclass(frozen=True)
class Field:
    """One value of a case: its meaning and unit, its kind and valid range (the one place a
    case's values are checked)."""
    name: str
    meaning: str
    unit: str = ""
    kind: type = float
    low: float = None           # valid range: low < value (low <= value when closed_low)
    high: float = None
    closed_low: bool = False
    closed_high: bool = True
    choices: tuple = ()

    def range_text(self):
        if self.choices:
            return "one of " + ", ".join(self.choices)
        if self.low is not None and self.high is not None and self.closed_low and \
                self.closed_high:
            text = f"between {self.low:g} and {self.high:g}"
            return f"an integer {text}" if self.kind is int else text
        parts = []
        if self.low is not None:
            parts.append(f"{'>=' if self.closed_low else '>'} {self.low:g}")
        if self.high is not None:
            parts.append(f"{'<=' if self.closed_high else '<'} {self.high:g}")
        text = " and ".join(parts)
        if self.kind is int:
            return f"an integer {text}".strip()
        return text or "a number"

    def check(self, value, source):
        """`value` as this field's kind, or CaseError naming the field, value and range."""
        unit = f" ({self.unit})" if self.unit else ""
        wrong = CaseError(f"{source}: {self.name}{unit} must be {self.range_text()}, "
                          f"got {value!r}")
        if self.kind is str:
            if not isinstance(value, str) or (self.choices and value not in self.choices):
                raise wrong
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            kind = "" if self.kind is int else "a number "
            raise CaseError(f"{source}: {self.name}{unit} must be {kind}{self.range_text()}, "
                            f"got {value!r}")
        if self.kind is int:
            if isinstance(value, float) and not value.is_integer():
                raise wrong
            value = int(value)
        else:
            value = float(value)
            if not math.isfinite(value):
                raise wrong
        if self.low is not None and (value < self.low or
                                     (value == self.low and not self.closed_low)):
            raise wrong
        if self.high is not None and (value > self.high or
                                      (value == self.high and not self.closed_high)):
            raise wrong
        return value


def _unit_interval(name, meaning):
    return Field(name, meaning, low=0.0, high=1.0, closed_low=True)


# in the order of the Case fields and of a written case file; a case's field names are the
# -var names of examples/bedload/in.bedload (Case.variables)
FIELDS = (
    Field("name", "the case's name: its output folder OUT/NAME (letters, digits, _ . -)",
          kind=str),
    Field("run", "the Table 1 run (1-5) whose values the fields not given take", kind=int,
          low=1, high=5, closed_low=True),
    Field("d", "grain diameter", "cm", low=0.0),
    Field("sigma_rel", "grain density / fluid density, sigma/rho", low=1.0),
    Field("rho", "fluid density", "g/cm^3", low=0.0),
    Field("nu", "kinematic viscosity", "cm^2/s", low=0.0),
    Field("g", "gravity", "cm/s^2", low=0.0),
    Field("h", "flow depth: the reflecting lid of the control volume", "cm", low=0.0),
    Field("ustar", "shear velocity u* (give it or slope)", "cm/s", low=0.0),
    Field("slope", "energy slope S: u* = sqrt(g h S) (give it or ustar)", low=0.0, high=1.0,
          closed_high=False),
    Field("taustar", "Shields number of Eq. 7's time step (default u*^2/((sigma/rho-1) g d))",
          low=0.0),
    Field("cm", "added-mass coefficient C_M", low=0.0, closed_low=True),
    Field("cd_inf", "drag coefficient at large Re, C_D = cd_inf + c_re/Re (Eq. 2)", low=0.0,
          closed_low=True),
    Field("c_re", "Stokes part of the drag coefficient, C_D = cd_inf + c_re/Re (Eq. 2)",
          low=0.0, closed_low=True),
    Field("kappa", "von Karman constant of the log law", low=0.0),
    Field("ks", "equivalent roughness k_s of the log law (default d)", "cm", low=0.0),
    Field("datum", "height of the log law's origin above the bed plane (an assumption; "
          "default 0)", "cm"),
    Field("width", "slice thickness W of the 2d control volume: N = n L W (an assumption; "
          "default pi d / 2, the 3d collision rate)", "cm", low=0.0),
    Field("bed", "bed style of fix bedload/wall", kind=str, choices=BEDS),
    Field("bed_seed", "seed of the random bed's heights (bed = random only; default 1)",
          kind=int, low=1, closed_low=True),
    _unit_interval("e", "tangential restitution at the bed (Eq. 3; default by bed style)"),
    _unit_interval("f", "normal restitution at the bed (Eq. 3; default by bed style)"),
    _unit_interval("e_p", "tangential restitution between grains (Eq. 5)"),
    _unit_interval("f_p", "normal restitution between grains (Eq. 5)"),
)
FIELD = {f.name: f for f in FIELDS}
NAME_PATTERN = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
# the values a Table 1 run fixes (the others follow from them: ks = d, e and f by bed style)
TABLE1_FIELDS = ("d", "sigma_rel", "rho", "nu", "g", "h", "ustar", "taustar", "cm", "cd_inf",
                 "c_re", "kappa")
# fields whose change makes the Table 1 label of tau* wrong: tau* is then computed from u*
LABEL_INPUTS = ("d", "sigma_rel", "g", "ustar", "slope")


@dataclass(frozen=True)
class Case:
    """One flume case: material, fluid, flow and bed (doc/model.md, sections 1-3, 5). Make one
    with make_case (defaults and checks) or case(run) (Table 1)."""
    name: str
    run: int            # Table 1 run, or None
    d: float            # grain diameter (cm)
    sigma_rel: float    # sigma/rho
    rho: float          # fluid density (g/cm^3)
    nu: float           # kinematic viscosity (cm^2/s)
    g: float            # gravity (cm/s^2)
    h: float            # water depth (cm)
    ustar: float        # shear velocity (cm/s), the input
    slope: float        # energy slope when u* came from it, else None
    taustar: float      # Shields number of Eq. 7 (Table 1: its label)
    cm: float           # added-mass coefficient
    cd_inf: float
    c_re: float
    kappa: float
    ks: float           # roughness (cm)
    datum: float        # origin of the log law above the bed plane (cm)
    width: float        # slice thickness W of the control volume (cm)
    bed: str            # regular, random or flat
    bed_seed: int       # random bed only, else None
    e: float            # bed restitution, tangential and normal
    f: float
    e_p: float          # grain-grain restitution, tangential and normal
    f_p: float

    @property
    def s(self):
        """sigma/rho (the name of the closed forms)."""
        return self.sigma_rel

    @property
    def label(self):
        """"run 3" for a Table 1 run, else the case's name."""
        return f"run {self.run}" if self.run is not None and self.name == f"run{self.run}" \
            else self.name

    @property
    def seed_offset(self):
        """Added to the job's seed (bedload.pipeline): the Table 1 run, 0 for other cases."""
        return self.run or 0

    def values(self):
        """{field: value} of the fields that are set (None left out): a case file's content."""
        return {f.name: getattr(self, f.name) for f in FIELDS if getattr(self, f.name) is not None}

    def variables(self):
        """The -var values of examples/bedload/in.bedload that make it run this case."""
        names = ("d", "sigma_rel", "rho", "nu", "g", "h", "ustar", "taustar", "cm", "cd_inf",
                 "c_re", "kappa", "ks", "datum", "width", "bed", "e", "f", "e_p", "f_p")
        variables = {"bl_run": self.run or 0, "case": self.name}
        variables.update({name: getattr(self, name) for name in names})
        if self.bed == "random":
            variables["bed_seed"] = self.bed_seed
        return variables

    @property
    def taustar_computed(self):
        """u*^2 / ((s - 1) g d): 2.5-7.3 % above the table's label, run 2 the most
        (doc/model.md, section 5)."""
        return physics.shields_number(self.ustar, self.s, self.g, self.d)

    @property
    def dt_eq7(self):
        """Eq. 7's time step (s) of the case's taustar (Table 1: its label)."""
        return physics.eq7_time_step(self.taustar, self.d, self.ustar)

    def flow_velocity(self, y):
        """The log law U(y) of the case's flow, y the height above the bed plane (cm/s):
        fix bedload/drag's `flow log ustar kappa ks datum` (physics.log_law_velocity)."""
        return physics.log_law_velocity(y, self.ustar, self.kappa, self.ks, self.datum)

    def rest_speed(self):
        """fix bedload/wall's `rest auto` threshold for the case's grains (cm/s)."""
        return float(physics.rest_speed(self.g, self.s, self.cm, self.d))

    def rate_scale(self):
        """sqrt((s - 1) g d^3), the transport rate of q* = 1 (cm^2/s)."""
        return physics.rate_scale(self.s, self.g, self.d)

    def mpm_rate(self, taustar=None):
        """Meyer-Peter & Mueller's q_B (cm^2/s) of tau* from u* unless `taustar` is given."""
        t = self.taustar_computed if taustar is None else taustar
        return physics.mpm_rate(t, self.s, self.g, self.d)

    def wong_parker_rate(self, taustar=None):
        """Wong & Parker's q_B (cm^2/s) of tau* from u* unless `taustar` is given."""
        t = self.taustar_computed if taustar is None else taustar
        return physics.wong_parker_rate(t, self.s, self.g, self.d)

    def grains_per_area(self, u_mean, taustar=None):
        """n = q_B / (A3 d^3 u_p): grains per unit bed area for the MPM rate (1/cm^2), of
        tau* u*^2/((s-1) g d) unless `taustar` is given (the table's label, say)."""
        return self.mpm_rate(taustar) / (A3 * self.d ** 3 * u_mean)

    def transport_rate(self, u_sum_mean, length, width=None):
        """q_B = A3 d^3 sum(u) / (L W) from the time mean of the summed grain velocity (W: the
        case's slice thickness unless given)."""
        width = self.width if width is None else width
        return A3 * self.d ** 3 * u_sum_mean / (length * width)


assert tuple(f.name for f in fields(Case)) == tuple(f.name for f in FIELDS)


def make_case(values, source="case", reference=None):
    """The Case of `values` ({field: value}, e.g. a case file's content), every value checked
    (CaseError names the field, the value and its range; `source` starts the message).

    Required: h and ustar or slope (u* = sqrt(g h S)), unless `run` names the Table 1 run
    whose values the fields not given take. Defaults: the reference material and fluid of
    potentials/bedload_reference.cgs (d, sigma_rel, rho, nu, g, cm, cd_inf, c_re, kappa),
    ks = d, bed regular (bed_seed 1 for random), e and f of the bed style (the reference's
    random-bed values for random, the regular bed's otherwise), e_p = f_p = 0.8, taustar
    u*^2/((sigma/rho - 1) g d) (a Table 1 run keeps its label unless d, sigma_rel, g, ustar or
    slope is given), name "run<R>" for `run` alone, else "case" (case files: the file's
    stem)."""
    unknown = [key for key in values if key not in FIELD]
    if unknown:
        raise CaseError(f"{source}: unknown field {unknown[0]!r} (valid: {', '.join(FIELD)})")
    given = {key: FIELD[key].check(value, source) for key, value in values.items()}
    if "name" in given and not NAME_PATTERN.match(given["name"]):
        raise CaseError(f"{source}: name must be letters, digits, '_', '.' or '-' (a folder "
                        f"name), got {given['name']!r}")
    if "ustar" in given and "slope" in given:
        raise CaseError(f"{source}: give ustar or slope, not both (got ustar = "
                        f"{given['ustar']!r}, slope = {given['slope']!r})")
    ref = read_reference() if reference is None else reference
    v = {key: ref[key] for key in TABLE1_FIELDS if key in ref}
    run = given.get("run")
    if run is not None:
        v.update(h=ref[f"h_{run}"], ustar=ref[f"ustar_{run}"], taustar=ref[f"taustar_{run}"])
        if set(given) == {"run"}:
            v["name"] = f"run{run}"
        if "taustar" not in given and any(key in given for key in LABEL_INPUTS):
            del v["taustar"]    # the label belongs to the table's flow
        if "slope" in given:
            del v["ustar"]
    v.update(given)
    if "h" not in v:
        raise CaseError(f"{source}: h (flow depth, cm) is required (or run, a Table 1 run)")
    if "ustar" not in v and "slope" not in v:
        raise CaseError(f"{source}: give ustar (shear velocity, cm/s) or slope (u* = "
                        f"sqrt(g h S)); neither is set")
    if "slope" in v:
        v["ustar"] = math.sqrt(v["g"] * v["h"] * v["slope"])
    if v["h"] <= 2.5 * v["d"]:
        raise CaseError(f"{source}: h (cm) must be > 2.5 d = {2.5 * v['d']:g} (stage 1 creates "
                        f"its grains between 1.5 d and h - d), got {v['h']!r}")
    if v["cd_inf"] == 0 and v["c_re"] == 0:
        raise CaseError(f"{source}: cd_inf and c_re must not both be 0 (no drag)")
    v.setdefault("ks", v["d"])
    v.setdefault("datum", 0.0)
    # pi d / 2: grains in the slice then meet as often as in 3d at the same n (the 2d
    # collision length 2 d per slice thickness W against the 3d cross-section pi d^2)
    v.setdefault("width", 0.5 * math.pi * v["d"])
    v.setdefault("bed", "regular")
    if v["bed"] == "random":
        v.setdefault("bed_seed", 1)
    elif "bed_seed" in v:
        raise CaseError(f"{source}: bed_seed applies to bed = 'random' only, got bed = "
                        f"{v['bed']!r}")
    style = "random" if v["bed"] == "random" else "regular"
    v.setdefault("e", ref[f"e_{style}"])
    v.setdefault("f", ref[f"f_{style}"])
    v.setdefault("e_p", GRAIN_RESTITUTION)
    v.setdefault("f_p", GRAIN_RESTITUTION)
    v.setdefault("taustar", v["ustar"] ** 2 / ((v["sigma_rel"] - 1.0) * v["g"] * v["d"]))
    v.setdefault("name", "case")
    return Case(**{f.name: v.get(f.name) for f in FIELDS})


def case(run, reference=None):
    """Table 1 run `run` (1-5) as a Case."""
    if run not in RUNS:
        raise CaseError(f"Table 1 has runs {RUNS}, not {run!r}")
    return make_case({"run": run}, f"Table 1 run {run}", reference)


def control_volume(case_, u_mean, target_grains, min_length_d=20, taustar=None):
    """(N, L): periodic length L (cm, whole grain diameters) and grain count N = n L W
    (W: the case's slice thickness, default pi d / 2) closest to `target_grains` for the MPM rate
    carried at velocity u_mean (of tau* `taustar` if given, else u*^2/((s-1) g d))."""
    n = case_.grains_per_area(u_mean, taustar)
    per_diameter = n * case_.d * case_.width    # grains per diameter of bed length in the slice
    length_d = max(min_length_d, int(round(target_grains / per_diameter)))
    grains = max(1, int(round(per_diameter * length_d)))
    return grains, length_d * case_.d
