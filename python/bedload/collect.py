"""Collecting a finished main job's statistics: for each case and stage, the online
statistics the styles wrote and the same recomputed offline from the dump and event files
(bedload.stats), read once each (bedload.readers).

    from bedload import collect
    st = collect.collect("results", 3)           # RunStatistics of Table 1 run 3
    st = collect.collect("results", "flume")     # of the case results/flume (its case file)
    st.modes["multi"].agreement()                # online against offline
"""

from dataclasses import dataclass, field

import numpy as np

from . import cases, model, stats
from .job import Settings, job_cases
from .layout import MODES, JobLayout, RunLayout, case_name, gz
from .readers import collision_event_chunks, read_converge, read_summary


@dataclass
class ModeStatistics:
    """Online and offline statistics of one stage."""
    summary: dict
    profile: stats.Profile                  # online (fix ave/chunk)
    profile_offline: stats.Profile          # offline (dump frames)
    wall_online: dict
    wall_offline: dict                      # None unless the event files were checked
    wall_samples: dict
    converge: np.ndarray
    trace: dict
    collision_online: stats.Pdf = None
    collision_offline: stats.Pdf = None
    collisions: dict = None
    collision_pair: dict = None

    def agreement(self):
        """Online against offline: L1 distance of p(y) on bins of d/2 with its sampling
        error, and the largest L1 distance among the wall PDFs (same events: round-off)."""
        on = stats.coarsen(self.profile, 5)
        off = stats.coarsen(self.profile_offline, 5)
        width = stats.bin_widths(on.centres)
        result = {"pdf_l1": stats.l1_distance(on.pdf, off.pdf, width)}
        if off.stderr_pdf is not None:
            # expected L1 distance of two independent estimates with these errors
            result["pdf_l1_sampling"] = float(np.sum(np.sqrt(2) * off.stderr_pdf * width) *
                                              np.sqrt(2 / np.pi))
        if self.wall_offline is not None:
            result["wall_l1_max"] = max(
                stats.l1_distance(self.wall_online[q].density, self.wall_offline[q].density,
                                  self.wall_online[q].width) for q in stats.WALL_QUANTITIES)
        if self.collision_online is not None and self.collision_offline is not None:
            result["collision_l1"] = stats.l1_distance(self.collision_online.density,
                                                       self.collision_offline.density,
                                                       self.collision_online.width)
        return result


@dataclass
class RunStatistics:
    name: str                # the case's name (its folder)
    case: model.Case
    modes: dict = field(default_factory=dict)

    @property
    def run(self):
        """The Table 1 run, None for another case."""
        return self.case.run


def stage_summary(directory):
    """The summary of a finished stage, with the job's wall_seconds when recorded."""
    files = RunLayout(directory)
    summary = read_summary(files.summary)
    if files.wall_seconds.exists():
        summary["wall_seconds"] = float(files.wall_seconds.read_text())
    return summary


def read_results(out, job):
    """{name: {mode: summary}} of the stages finished in `out`, as bedload.pipeline.run_all
    returns them; `job`: Settings (its cases) or Cases, Table 1 runs or names."""
    job = job_cases(job) if isinstance(job, Settings) else job
    where = JobLayout(out)
    results = {}
    for case in job:
        stages = {mode: where.stage(case, mode) for mode in MODES}
        results[case_name(case)] = {mode: stage_summary(files.folder)
                                    for mode, files in stages.items()
                                    if files.summary.exists()}
    return results


def collect_mode(directory, check_events=False):
    """The statistics of one stage: what the styles wrote online (fix ave/chunk, the wall's
    and the collisions' histograms, the convergence), p(y) again from the dump frames with
    its sampling error, the traced trajectories and one collision between two traced
    grains (from the start of the collision events only). With `check_events`, the wall and
    collision PDFs are recomputed from their whole event files too (round-off agreement
    with the online ones; the tests check it on every run)."""
    files = RunLayout(directory)
    summary = stage_summary(files.folder)
    profile = stats.online_profile(files.profile)
    profile_offline = stats.offline_profile(files.dump, profile.edges,
                                            first_step=profile.first_sample_step)
    wall_online = stats.online_wall_pdfs(files.wall_hist)
    wall_offline = samples = None
    if check_events:
        wall_offline, samples = stats.offline_wall_pdfs(gz(files.wall_events), wall_online)
    trace = stats.trajectories(files.trace)
    data = ModeStatistics(summary, profile, profile_offline, wall_online, wall_offline, samples,
                          read_converge(files.converge), trace)
    if files.collision_hist.exists():
        data.collision_online = stats.online_collision_pdf(files.collision_hist)
        events = gz(files.collision_events)
        if check_events:
            data.collision_offline, data.collisions = stats.offline_collision_pdf(
                events, data.collision_online)
        if trace:
            steps = np.concatenate([t[:, 0] for t in trace.values()])
            # the first collision of two traced grains: the events are scanned from the
            # start, a piece at a time, until one is found (or the trace has ended)
            pieces = [data.collisions] if check_events else \
                collision_event_chunks(events, last_step=int(steps.max()))
            for piece in pieces:
                found = stats.collision_in_trace(piece, steps, set(trace))
                if found:
                    _, a, b, step = found
                    data.collision_pair = {"a": a, "b": b, "step": step, "dt": summary["dt"]}
                    break
    return data


def case_of(out, case):
    """The Case of `case`: a Case, a Table 1 run number, or the name of a case folder of
    `out` (read from its case file)."""
    if isinstance(case, model.Case):
        return case
    if isinstance(case, int):
        return model.case(case)
    return cases.read_case(JobLayout(out).case_file(case))


def collect(out, case, check_events=False):
    """RunStatistics of one case of the job in `out` (a Case, Table 1 run or name);
    `check_events`: see collect_mode."""
    c = case_of(out, case)
    st = RunStatistics(c.name, c)
    for mode in MODES:
        files = JobLayout(out).stage(c, mode)
        if files.summary.exists():
            st.modes[mode] = collect_mode(files.folder, check_events)
    return st
