"""Statistics of a BEDLOAD run, online and offline (doc/model.md, section 6).

Online: what the styles and LAMMPS's averaging fixes wrote while running (fix ave/chunk
profile of p(y), u_p(y), v_p(y); fix bedload/wall's histogram array; fix
bedload/collisions' height histogram; the summary the input script prints).
Offline: the same quantities recomputed from the dump and event files, on the same bins.

    from bedload import stats
    from bedload.layout import JobLayout
    stage = JobLayout("results").stage(3, "single")     # the files of run 3, stage 1
    online = stats.online_profile(stage.profile)
    offline = stats.offline_profile(stage.dump, online.edges,
                                    first_step=online.first_sample_step)

Every PDF here is a probability density over its bins (counts / (in-range samples x bin
width)), so it integrates to 1 over its range; `integral` checks it.

The files are read by bedload.readers; a malformed one raises its ReaderError.
"""

from dataclasses import dataclass, field

import numpy as np

from .readers import (DumpFile, DumpFormatError, OutputFormatError, read_chunk_blocks,
                      read_collision_events, read_vector_blocks, read_wall_events)

# columns of fix bedload/wall's histogram array: quantity q has bin centres in column 2q-1
# and densities in column 2q (doc/fix_bedload_wall.rst)
WALL_QUANTITIES = ("u_in", "v_in", "u_out", "v_out", "angle_in", "angle_out", "hop_length",
                   "hop_height")

@dataclass
class Pdf:
    """A binned probability density."""
    centres: np.ndarray
    density: np.ndarray
    samples: int = 0

    @property
    def width(self):
        return bin_widths(self.centres)

    @property
    def edges(self):
        return edges_from_centres(self.centres)

    def integral(self):
        return float(np.sum(self.density * self.width))

    def mean(self):
        total = self.integral()
        return float(np.sum(self.centres * self.density * self.width) / total) if total else np.nan


def bin_widths(centres):
    centres = np.asarray(centres, dtype=float)
    if centres.size < 2:
        raise ValueError("need two bins or more to know the bin width")
    return np.full(centres.shape, (centres[-1] - centres[0]) / (centres.size - 1))


def edges_from_centres(centres):
    centres = np.asarray(centres, dtype=float)
    width = bin_widths(centres)[0]
    return np.concatenate([centres - width / 2, [centres[-1] + width / 2]])


def histogram_pdf(samples, edges):
    """Pdf of `samples` over `edges` (in-range samples only, like the styles' arrays)."""
    samples = np.asarray(samples, dtype=float)
    edges = np.asarray(edges, dtype=float)
    counts, _ = np.histogram(samples, bins=edges)
    total = counts.sum()
    width = np.diff(edges)
    density = counts / (total * width) if total else np.zeros_like(width)
    return Pdf(0.5 * (edges[:-1] + edges[1:]), density, int(total))


# -- online statistics ----------------------------------------------------------------------

@dataclass
class Profile:
    """Height statistics: p(y) (1/length), u_p(y), v_p(y) on bins `centres`."""
    centres: np.ndarray
    pdf: np.ndarray
    u: np.ndarray
    v: np.ndarray
    step: int = 0
    first_sample_step: int = 0
    stderr_pdf: np.ndarray = field(default=None)

    @property
    def edges(self):
        return edges_from_centres(self.centres)

    def integral(self):
        return float(np.sum(self.pdf * bin_widths(self.centres)))

    def mean_u(self):
        """Grain-weighted mean streamwise velocity."""
        w = self.pdf * bin_widths(self.centres)
        return float(np.sum(w * self.u) / np.sum(w))


def online_profile(path, block=-1):
    """p(y), u_p(y), v_p(y) from the fix ave/chunk file of in.bedload (running averages;
    the last block by default, which covers the whole run)."""
    blocks = read_chunk_blocks(path)
    chosen = blocks[block]
    width = bin_widths(chosen.coord)
    total = chosen.count.sum()
    pdf = chosen.count / (total * width) if total else np.zeros_like(width)
    # blocks are equally long: the first sample of block 1 is one block before its end
    block_steps = blocks[1].step - blocks[0].step if len(blocks) > 1 else None
    first = blocks[0].step - block_steps if block_steps else None
    return Profile(chosen.coord, pdf, chosen.values.get("vx"), chosen.values.get("vy"),
                   chosen.step, first)


def online_wall_pdfs(path):
    """The last output of fix bedload/wall's histogram array: dict quantity -> Pdf."""
    _, table = read_vector_blocks(path)[-1]
    if table.shape[1] < 2 * len(WALL_QUANTITIES):
        raise OutputFormatError(f"{path}: {table.shape[1]} columns, expected 16")
    return {q: Pdf(table[:, 2 * k], table[:, 2 * k + 1]) for k, q in enumerate(WALL_QUANTITIES)}


def online_collision_pdf(path):
    """The last output of fix bedload/collisions' height histogram: Pdf over y."""
    _, table = read_vector_blocks(path)[-1]
    return Pdf(table[:, 0], table[:, 1])


# -- offline statistics ---------------------------------------------------------------------

def offline_wall_pdfs(events_path, like):
    """The wall's eight PDFs recomputed from its event file on the bins of `like` (the
    online dict), plus the sample arrays themselves."""
    contacts, hops = read_wall_events(events_path)
    samples = {q: contacts[q] for q in WALL_QUANTITIES[:6]}
    samples["hop_length"] = hops["length"]
    samples["hop_height"] = hops["height"]
    return {q: histogram_pdf(samples[q], like[q].edges) for q in WALL_QUANTITIES}, samples


def offline_collision_pdf(events_path, like):
    events = read_collision_events(events_path)
    return histogram_pdf(events["y"], like.edges), events


def offline_profile(dump_path, edges, first_step=0, batches=10):
    """p(y), u_p(y), v_p(y) from the frames of a dump (columns y, vx, vy) at or after
    `first_step`, on `edges`; with the standard error of p(y) from batch means."""
    edges = np.asarray(edges, dtype=float)
    nb = edges.size - 1
    width = np.diff(edges)
    dump = DumpFile(dump_path)
    try:
        _, data = dump.stacked(("y", "vx", "vy"), first_step)    # every frame at once
        frames = [data[k] for k in range(data.shape[0])] if data.shape[0] else []
    except DumpFormatError:    # grains came or went: frame by frame
        frames = [np.column_stack([f["y"], f["vx"], f["vy"]]) for f in dump
                  if f.timestep >= first_step]
    if not frames:
        raise OutputFormatError(f"{dump_path}: no frames at or after step {first_step}")
    counts = np.zeros((len(frames), nb))
    usum = np.zeros(nb)
    vsum = np.zeros(nb)
    for k, frame in enumerate(frames):
        index = np.searchsorted(edges, frame[:, 0], side="right") - 1
        inside = (index >= 0) & (index < nb)
        counts[k] = np.bincount(index[inside], minlength=nb)
        usum += np.bincount(index[inside], weights=frame[inside, 1], minlength=nb)
        vsum += np.bincount(index[inside], weights=frame[inside, 2], minlength=nb)
    total = counts.sum(axis=0)
    pdf = total / (total.sum() * width)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(total > 0, usum / total, 0.0)
        v = np.where(total > 0, vsum / total, 0.0)
    stderr = None
    if counts.shape[0] >= batches >= 2:
        parts = np.array_split(counts, batches)
        batch_pdf = np.array([p.sum(axis=0) / (p.sum() * width) for p in parts])
        stderr = batch_pdf.std(axis=0, ddof=1) / np.sqrt(batches)
    return Profile(0.5 * (edges[:-1] + edges[1:]), pdf, u, v, stderr_pdf=stderr)


def coarsen(profile, factor):
    """The profile on bins `factor` times wider (p summed, u and v weighted by p)."""
    nb = profile.centres.size // factor * factor
    shape = (-1, factor)
    w = profile.pdf[:nb].reshape(shape)
    pdf = w.mean(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(w.sum(axis=1) > 0, (w * profile.u[:nb].reshape(shape)).sum(axis=1) /
                     w.sum(axis=1), 0.0)
        v = np.where(w.sum(axis=1) > 0, (w * profile.v[:nb].reshape(shape)).sum(axis=1) /
                     w.sum(axis=1), 0.0)
    stderr = None
    if profile.stderr_pdf is not None:
        # batch errors of neighbouring fine bins are correlated: add them (an upper bound)
        stderr = profile.stderr_pdf[:nb].reshape(shape).mean(axis=1)
    return Profile(profile.centres[:nb].reshape(shape).mean(axis=1), pdf, u, v,
                   profile.step, profile.first_sample_step, stderr)


def l1_distance(a, b, width):
    """integral |a - b| for two densities on the same bins."""
    return float(np.sum(np.abs(np.asarray(a) - np.asarray(b)) * np.asarray(width)))


# -- trajectories and one collision ----------------------------------------------------------

def trajectories(trace_path, ids=None):
    """dict id -> rows (time step, xu, y, vx, vy) from the trace dump of in.bedload."""
    dump = DumpFile(trace_path)
    columns = ("id", "xu", "y", "vx", "vy")
    try:
        steps, data = dump.stacked(columns)    # the same traced grains in every frame
    except DumpFormatError:
        steps = None
    rows = {}
    if steps is not None:
        for k, atom in enumerate(data[0, :, 0].astype(int) if steps.size else ()):
            if ids is None or atom in ids:
                rows[int(atom)] = np.column_stack([steps, data[:, k, 1:]])
        return rows
    for frame in dump:    # grains came or went: frame by frame
        for k, atom in enumerate(frame["id"].astype(int)):
            if ids is None or atom in ids:
                rows.setdefault(int(atom), []).append(
                    (frame.timestep,) + tuple(frame[c][k] for c in columns[1:]))
    return {atom: np.array(r) for atom, r in rows.items()}


def collision_in_trace(collisions, traced_steps, traced_ids, window=20):
    """The first collision between two traced grains with `window` traced steps on each
    side, as (row index, id_a, id_b, step), or None."""
    lo, hi = traced_steps.min() + window, traced_steps.max() - window
    traced = np.fromiter(traced_ids, dtype=float)
    step = collisions["step"]
    hits = np.flatnonzero(np.isin(collisions["id_a"], traced) &
                          np.isin(collisions["id_b"], traced) & (step >= lo) & (step <= hi))
    if not hits.size:
        return None
    k = int(hits[0])
    return k, int(collisions["id_a"][k]), int(collisions["id_b"][k]), int(step[k])
