"""The paper's figures as numbers (doc/reproduction.md): for each figure of doc/model.md,
section 6, the statistics that decide whether its stated trend appears, from the files of
one stage (bedload.layout.RunLayout), under a chosen way of sampling them (`Sampling`).

    from bedload import reproduction
    case = bedload.model.case(3)
    figures = reproduction.stage_figures("results/run3/single", case)
    figures["contacts"]["v_ratio"]           # -<v_out>/<v_in> over the bed contacts
    figures["profile"]["peak_y_d"]           # height of the p(y) maximum (d)
    moving = reproduction.Sampling(profile_grains="moving", contacts="airborne")
    reproduction.stage_figures("results/run3/single", case, moving)

The package's own statistics (fix bedload/wall, fix ave/chunk) take one choice each; the
paper states none. `Sampling` names the others, each computed offline from the same event
and dump files:

* contacts: `all` (every rebound fix bedload/wall records, its default), `no_rest` (without
  the contacts at which the grain comes to rest: its normal rebound speed below the rest
  threshold), `airborne` (also without the rebounds of resting grains that run into the
  next bed grain: only grains arriving from a hop);
* velocities: `contact` (the velocities interpolated to the moment of contact, the wall's)
  or `step_ends` (the velocities at the ends of the step that holds the contact: the last
  step end before it and the first after, as a time-stepping scheme without interpolation
  samples them; needs the every-step trace dump, so only the traced grains' contacts);
* profile_grains: `all` (every grain, fix ave/chunk's) or `moving` (without resting grains,
  state 2 of fix bedload/wall, from the dump frames);
* origin: where y = 0 lies for p(y) and the hop heights: `plane` (the bed grains' centres,
  the package's) or `crest` (their tops, half a bed grain higher);
* hops: `all` (every hop from one bed contact to the next, the wall's) or `saltations`
  (only hops in which the grain's bottom rises at least d/2 above the crest of the bed:
  its centre SALTATION_HEIGHT = 1.5 d above the bed plane; the rest are the bounces from
  one bed grain to the next that a flume observer sees as rolling).
"""

from dataclasses import dataclass

import numpy as np

from . import readers, stats
from .readers import DumpFile, read_wall_events
from .layout import RunLayout, gz

CONTACT_CHOICES = ("all", "no_rest", "airborne")
VELOCITY_CHOICES = ("contact", "step_ends")
PROFILE_CHOICES = ("all", "moving")
ORIGIN_CHOICES = ("plane", "crest")
HOP_CHOICES = ("all", "saltations")
SALTATION_HEIGHT = 1.5       # d: centre height above the bed plane of a saltation's top
UPPER_LAYER = 1.5            # d: p(y)'s maximum above the bed layer is sought above this
RESTING = 2                  # fix bedload/wall's per-atom state of a grain resting on the bed
PROFILE_BIN = 0.1            # bins of p(y), in d (in.bedload's)


@dataclass(frozen=True)
class Sampling:
    """How the statistics are sampled (module docstring); the defaults are the package's."""
    contacts: str = "all"
    velocities: str = "contact"
    profile_grains: str = "all"
    origin: str = "plane"
    hops: str = "all"

    def __post_init__(self):
        for name, choices in (("contacts", CONTACT_CHOICES), ("velocities", VELOCITY_CHOICES),
                              ("profile_grains", PROFILE_CHOICES), ("origin", ORIGIN_CHOICES),
                              ("hops", HOP_CHOICES)):
            if getattr(self, name) not in choices:
                raise ValueError(f"Sampling: {name} must be one of {', '.join(choices)}, "
                                 f"got {getattr(self, name)!r}")


def rest_speed(case, bed_rest="auto"):
    """fix bedload/wall's rest threshold (cm/s): `bed_rest` when a speed, else rest auto's
    sqrt(2 g' 0.01 d), g' = g (s - 1)/(s + C_M) (doc/fix_bedload_wall.rst)."""
    if bed_rest != "auto":
        return float(bed_rest)
    return case.rest_speed()


def origin_height(case, sampling):
    """Height of y = 0 above the bed plane (cm): 0, or half a bed grain for the crest."""
    return 0.5 * case.d if sampling.origin == "crest" else 0.0


def classify_contacts(contacts, case, dt, bed_rest="auto"):
    """(rest, rolling): boolean arrays over the contact rows. rest: the grain comes to rest
    there (normal rebound speed f |v.n| below the threshold, or v.n >= 0); rolling: the
    rebound of a resting grain off the bed grain it ran into, which fix bedload/wall records
    at the end of the step (an interpolated contact falls inside it)."""
    alpha = np.radians(contacts["alpha"])
    normal_speed = -np.sin(alpha) * contacts["u_in"] + np.cos(alpha) * contacts["v_in"]
    rest = (normal_speed >= 0.0) | (case.f * -normal_speed < rest_speed(case, bed_rest))
    # LAMMPS's time is step x dt: one time step throughout, as in.bedload runs
    at_step_end = np.abs(contacts["time"] - contacts["step"] * dt) <= 1e-9 * dt
    return rest, at_step_end & ~rest


def _summary_stats(values):
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return np.nan, np.nan
    return float(values.mean()), float(values.std())


def trace_velocities(trace_path):
    """(steps, ids, vx, vy) of every row of the every-step trace dump."""
    steps, ids, vx, vy = [], [], [], []
    for frame in DumpFile(trace_path):
        n = frame["id"].size
        steps.append(np.full(n, frame.timestep, dtype=np.int64))
        ids.append(frame["id"].astype(np.int64))
        vx.append(frame["vx"])
        vy.append(frame["vy"])
    if not steps:
        return tuple(np.zeros(0, dtype=t) for t in (np.int64, np.int64, float, float))
    return np.concatenate(steps), np.concatenate(ids), np.concatenate(vx), np.concatenate(vy)


def step_end_velocities(contacts, trace_path):
    """For the contacts of traced grains whose step is in the trace with the step before it:
    (rows, u_before, v_before, u_after, v_after), the velocities at the start and at the end
    of the step that holds the contact (the first contact of a grain in a step only)."""
    steps, ids, vx, vy = trace_velocities(trace_path)
    step = contacts["step"].astype(np.int64)
    atom = contacts["id"].astype(np.int64)
    # one key per (step, grain): K above every grain id of both files
    k = int(max(ids.max(initial=0), atom.max(initial=0))) + 1
    keys = steps * k + ids
    order = np.argsort(keys, kind="stable")
    keys, vx, vy = keys[order], vx[order], vy[order]
    found = []
    for offset in (1, 0):    # the end of the step before (the start of the contact's), its own
        wanted = (step - offset) * k + atom
        if keys.size == 0:
            found.append((np.zeros(step.size, dtype=np.int64), np.zeros(step.size, bool)))
            continue
        at = np.clip(np.searchsorted(keys, wanted), 0, keys.size - 1)
        found.append((at, keys[at] == wanted))
    traced = np.flatnonzero(found[0][1] & found[1][1])
    # the first contact of a grain in a step (rows are in time order within a step)
    _, first = np.unique(step[traced] * k + atom[traced], return_index=True)
    rows = np.sort(traced[first])
    before, after = found[0][0][rows], found[1][0][rows]
    return rows, vx[before], vy[before], vx[after], vy[after]


def contact_figures(contacts, case, dt, sampling, trace_path=None, bed_rest="auto"):
    """Means (and spreads) of the velocities and angles at the bed contacts chosen by
    `sampling`: u_in, v_in, u_out, v_out (cm/s), v_ratio = -<v_out>/<v_in>, angle_in,
    angle_out (degrees), the share of rest and rolling contacts among all."""
    rest, rolling = classify_contacts(contacts, case, dt, bed_rest)
    keep = np.ones(rest.size, dtype=bool)
    if sampling.contacts in ("no_rest", "airborne"):
        keep &= ~rest
    if sampling.contacts == "airborne":
        keep &= ~rolling
    if sampling.velocities == "step_ends":
        if trace_path is None:
            raise ValueError("Sampling velocities = step_ends needs the trace dump")
        rows, u_in, v_in, u_out, v_out = step_end_velocities(contacts, trace_path)
        chosen = keep[rows]
        u_in, v_in, u_out, v_out = u_in[chosen], v_in[chosen], u_out[chosen], v_out[chosen]
        # the same contacts at their interpolated velocities: the paired comparison (the
        # traced grains are a sample of all)
        same = {key: value[rows[chosen]] for key, value in contacts.items()}
        paired = contact_figures(same, case, dt, Sampling(contacts="all"), None, bed_rest)
    else:
        u_in, v_in = contacts["u_in"][keep], contacts["v_in"][keep]
        u_out, v_out = contacts["u_out"][keep], contacts["v_out"][keep]
    result = {"samples": int(u_in.size), "rest_share": float(rest.mean()) if rest.size else np.nan,
              "rolling_share": float(rolling.mean()) if rolling.size else np.nan}
    for name, values in (("u_in", u_in), ("v_in", v_in), ("u_out", u_out), ("v_out", v_out)):
        result[name], result[name + "_std"] = _summary_stats(values)
    angle_in = np.degrees(np.arctan2(-v_in, u_in))
    angle_out = np.degrees(np.arctan2(v_out, u_out))
    result["angle_in"], result["angle_in_std"] = _summary_stats(angle_in)
    result["angle_out"], result["angle_out_std"] = _summary_stats(angle_out)
    result["v_ratio"] = -result["v_out"] / result["v_in"] if u_in.size else np.nan
    if sampling.velocities == "step_ends":
        result["paired"] = {key: value for key, value in paired.items() if key != "paired"}
    return result


def _mode(values, width, low=0.0):
    """Centre of the fullest bin of width `width` from `low` (a PDF's maximum)."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return np.nan
    index = np.floor((values - low) / width).astype(np.int64)
    index = index[index >= 0]
    if index.size == 0:
        return np.nan
    return float(low + (np.argmax(np.bincount(index)) + 0.5) * width)


def hop_figures(hops, case, sampling):
    """Hop length and height (in d; height above `sampling.origin`) of all hops or of the
    saltations: mean, median, spread, the share of bounces (hops below 1 d long), the mean
    velocity of a hop (total length / total duration, cm/s) and the hop count."""
    d = case.d
    keep = np.ones(hops["length"].size, dtype=bool)
    if sampling.hops == "saltations":
        keep = hops["height"] >= SALTATION_HEIGHT * d
    length = hops["length"][keep] / d
    height = (hops["height"][keep] - origin_height(case, sampling)) / d
    duration = hops["duration"][keep]
    result = {"hops": int(length.size),
              "saltation_share": float(np.mean(hops["height"] >= SALTATION_HEIGHT * d))
              if keep.size else np.nan}
    result["length_d"], result["length_std_d"] = _summary_stats(length)
    result["height_d"], result["height_std_d"] = _summary_stats(height)
    result["length_median_d"] = float(np.median(length)) if length.size else np.nan
    result["height_median_d"] = float(np.median(height)) if height.size else np.nan
    result["bounce_share"] = float(np.mean(length < 1.0)) if length.size else np.nan
    result["velocity"] = float(length.sum() * d / duration.sum()) if duration.sum() > 0 \
        else np.nan
    return result


def height_figures(heights_d, low=0.0):
    """p(y) on bins of d/10 from `low` (heights in d): its maximum (position, value in 1/d),
    mean, standard deviation, skewness, and the position of its maximum above the bed
    layer (centres UPPER_LAYER above the bed plane), NaN where p has none there."""
    heights_d = np.asarray(heights_d, dtype=float)
    if heights_d.size == 0:
        return {"samples": 0}
    p = stats.histogram_pdf(heights_d, np.arange(low, heights_d.max() + PROFILE_BIN,
                                                 PROFILE_BIN))
    pdf, centres = p.density, p.centres
    peak = int(np.argmax(pdf))
    mean, std = _summary_stats(heights_d)
    skew = float(np.mean(((heights_d - mean) / std) ** 3)) if std > 0 else np.nan
    # the maximum above the bed layer (of p smoothed over 5 bins, d/2): NaN where p only
    # falls from there up (no maximum of its own)
    smooth = np.convolve(pdf, np.ones(5) / 5, mode="same")
    upper = np.flatnonzero(centres - low >= UPPER_LAYER)    # centres - low: above the plane
    upper_peak = np.nan
    if upper.size > 2:
        k = upper[int(np.argmax(smooth[upper]))]
        if k != upper[0] and k != upper[-1]:
            upper_peak = float(centres[k])
    return {"samples": int(heights_d.size), "peak_y_d": float(centres[peak]),
            "peak_pdf_d": float(pdf[peak]), "mean_d": mean, "std_d": std, "skewness": skew,
            "upper_peak_y_d": upper_peak}


def dump_heights(dump_path, first_step=0):
    """(y, state) of every grain of every dump frame at or after `first_step`."""
    heights, states = [], []
    for frame in DumpFile(dump_path):
        if frame.timestep < first_step:
            continue
        heights.append(frame["y"])
        states.append(frame["f_bed[1]"])
    if not heights:
        return np.zeros(0), np.zeros(0)
    return np.concatenate(heights), np.concatenate(states)


def profile_figures(heights, states, case, sampling):
    """p(y) of the dumped grains (`heights`, cm above the bed plane, with their wall
    `states`): all, or those not resting; heights above `sampling.origin`, in d
    (height_figures)."""
    y = heights[states != RESTING] if sampling.profile_grains == "moving" else heights
    low = -origin_height(case, sampling) / case.d
    y = y / case.d + low
    return height_figures(y[y >= low], low=low)


def velocity_profile_figures(profile, case, heights_d=(1.5, 3.0)):
    """u_p(y) of fix ave/chunk (all grains, heights above the bed plane) at `heights_d`, and
    its ratio to the log-law flow U(y) there (the grains' lag behind the fluid)."""
    result = {}
    for h in heights_d:
        index = int(np.argmin(np.abs(profile.centres / case.d - h)))
        empty = profile.u is None or profile.pdf[index] == 0
        u = np.nan if empty else float(profile.u[index])    # no grain ever there
        flow = float(case.flow_velocity(profile.centres[index]))
        result[f"u_p_{h:g}d"] = u
        result[f"u_p_over_U_{h:g}d"] = u / flow if flow else np.nan
    result["u_p_mean"] = profile.mean_u()
    return result


def collision_figures(collisions, case):
    """Heights of the grain-grain collision points (in d above the bed plane: mean, spread,
    PDF maximum on bins of d/10) and, across one collision, the mean changes of the grain
    that was faster streamwise before it (du < 0: it is slowed; dv: its vertical kick)."""
    y = collisions["y"] / case.d
    result = {"collisions": int(y.size)}
    result["height_d"], result["height_std_d"] = _summary_stats(y)
    result["height_mode_d"] = _mode(y, PROFILE_BIN)
    if y.size:
        a_faster = collisions["ua"] >= collisions["ub"]
        du = np.where(a_faster, collisions["ua_after"] - collisions["ua"],
                      collisions["ub_after"] - collisions["ub"])
        dv = np.where(a_faster, collisions["va_after"] - collisions["va"],
                      collisions["vb_after"] - collisions["vb"])
        result["faster_du"], result["faster_dv"] = float(du.mean()), float(dv.mean())
        result["faster_dv_up_share"] = float((dv > 0).mean())
    return result


def _written(path):
    """`path`, or its gzip-compressed copy where the pipeline replaced it (bedload.layout.gz)."""
    return path if path.exists() else gz(path)


class StageData:
    """The files of one stage (a RunLayout folder), each read once when first needed."""

    def __init__(self, directory):
        self.files = RunLayout(directory)
        self._cache = {}

    def _get(self, name, read):
        if name not in self._cache:
            self._cache[name] = read()
        return self._cache[name]

    @property
    def summary(self):
        return self._get("summary", lambda: readers.read_summary(self.files.summary))

    @property
    def wall_events(self):
        """(contacts, hops) of the wall's event file."""
        return self._get("wall", lambda: read_wall_events(_written(self.files.wall_events)))

    @property
    def online_profile(self):
        return self._get("profile", lambda: stats.online_profile(self.files.profile))

    @property
    def heights(self):
        """(y, state) of the dump frames in the statistics window."""
        return self._get("heights", lambda: dump_heights(
            self.files.dump, self.online_profile.first_sample_step or 0))

    @property
    def trace(self):
        return _written(self.files.trace)

    @property
    def collisions(self):
        path = _written(self.files.collision_events)
        if not path.exists():
            return None
        return self._get("collisions", lambda: readers.read_collision_events(path))


def stage_figures(stage, case, sampling=Sampling(), bed_rest="auto"):
    """Every figure's statistics of `stage` (a RunLayout folder, or its StageData to reuse
    what it read) of `case`, sampled as `sampling` says: dict with keys summary (the stage's
    summary.txt), control_volume, contacts, hops, profile, velocity_profile and, in multi,
    collisions."""
    data = stage if isinstance(stage, StageData) else StageData(stage)
    summary = data.summary
    contacts, hops = data.wall_events
    result = {
        "summary": summary,
        "control_volume": {"grains": int(summary["grains"]), "length_d": summary["length"] / case.d,
                           "grains_per_d": summary["grains"] * case.d / summary["length"]},
        "contacts": contact_figures(contacts, case, summary["dt"], sampling,
                                    data.trace if sampling.velocities == "step_ends" else None,
                                    bed_rest),
        "hops": hop_figures(hops, case, sampling),
        "profile": profile_figures(*data.heights, case, sampling),
        "velocity_profile": velocity_profile_figures(data.online_profile, case)}
    if data.collisions is not None:
        result["collisions"] = collision_figures(data.collisions, case)
    return result
