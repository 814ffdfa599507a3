"""The main job's report: one Markdown page with every figure and a table of per-run
figures, from the files the two stages wrote (bedload.pipeline).

    from bedload import report
    report.write_report("results", settings)           # results/report.md, results/figures/
    st = report.collect("results", 3)                   # RunStatistics of run 3
"""

import os
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import __version__, model, paths, plots, stats
from .pipeline import stage_dir, stage_summary

HOP_SCALE = {"hop_length": lambda st: st.case.d, "hop_height": lambda st: st.case.d}


@dataclass
class ModeStatistics:
    """Online and offline statistics of one stage."""
    summary: dict
    profile: stats.Profile                  # online (fix ave/chunk)
    profile_offline: stats.Profile          # offline (dump frames)
    wall_online: dict
    wall_offline: dict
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
    run: int
    case: model.Case
    modes: dict = field(default_factory=dict)


def collect_mode(directory):
    directory = Path(directory)
    summary = stage_summary(directory)
    profile = stats.online_profile(directory / "profile.txt")
    profile_offline = stats.offline_profile(directory / "grains.dump.gz", profile.edges,
                                            first_step=profile.first_sample_step)
    wall_online = stats.online_wall_pdfs(directory / "wall_hist.txt")
    wall_offline, samples = stats.offline_wall_pdfs(directory / "wall.events.gz", wall_online)
    trace = stats.trajectories(directory / "trace.dump")
    data = ModeStatistics(summary, profile, profile_offline, wall_online, wall_offline, samples,
                          stats.read_converge(directory / "converge.txt"), trace)
    if (directory / "collisions_hist.txt").exists():
        data.collision_online = stats.online_collision_pdf(directory / "collisions_hist.txt")
        data.collision_offline, data.collisions = stats.offline_collision_pdf(
            directory / "collisions.events.gz", data.collision_online)
        if trace:
            steps = np.concatenate([t[:, 0] for t in trace.values()])
            found = stats.collision_in_trace(data.collisions, steps, set(trace))
            if found:
                _, a, b, step = found
                data.collision_pair = {"a": a, "b": b, "step": step, "dt": summary["dt"]}
    return data


def collect(out, run):
    st = RunStatistics(run, model.case(run))
    for mode in plots.MODES:
        directory = stage_dir(out, run, mode)
        if (directory / "summary.txt").exists():
            st.modes[mode] = collect_mode(directory)
    return st


def table_rows(runs):
    """Per-run figures: one dict per run."""
    rows = []
    for run, st in runs:
        c = st.case
        row = {"run": run, "tau*": c.taustar, "tau* (u*)": c.taustar_computed,
               "u*": c.ustar, "q_MPM": c.mpm_rate(), "q_WP": c.wong_parker_rate()}
        for mode, data in st.modes.items():
            s = data.summary
            row[f"{mode} N"] = int(s["grains"])
            row[f"{mode} L/d"] = s["length"] / c.d
            row[f"{mode} hop length/d"] = s["hop_length"] / c.d
            row[f"{mode} hop height/d"] = s["hop_height"] / c.d
            row[f"{mode} u_p"] = s["u_mean"]
            row[f"{mode} q_B"] = s["q_b"] * (1.0 if mode == "multi" else np.nan)
            row[f"{mode} collision rate"] = s["collision_rate"]
            # the pair's contact solve: steps that left an overlap above its tolerance
            row[f"{mode} tolerance missed"] = s.get("tolerance_missed", np.nan)
            row[f"{mode} solve contacts"] = s.get("solve_contacts_mean", np.nan)
            row[f"{mode} simulated s"] = s["stats_time"]
            row[f"{mode} blocks"] = int(s["blocks"])
            row[f"{mode} converged"] = "yes" if s["converged"] else "no"
            row[f"{mode} wall s"] = s.get("wall_seconds", np.nan)
            row[f"{mode} agreement"] = data.agreement()
        rows.append(row)
    return rows


def lammps_version(log):
    """The version in a LAMMPS log's first line, "LAMMPS (29 Sep 2021 - Update 2)" ->
    "29 Sep 2021 - Update 2"; None when the file is missing or does not start so."""
    try:
        with open(log, errors="replace") as stream:
            first = stream.readline()
    except OSError:
        return None
    match = re.match(r"LAMMPS \((.+)\)\s*$", first)
    return match.group(1) if match else None


def git_commit(folder=None):
    """`git describe --always --dirty` of the source tree (bedload.paths.root()), or
    "unknown" outside a git clone or without git."""
    try:
        folder = paths.root() if folder is None else folder
        proc = subprocess.run(["git", "-C", str(folder), "describe", "--always", "--dirty"],
                              capture_output=True, text=True, timeout=30,
                              stdin=subprocess.DEVNULL)
    except (OSError, subprocess.SubprocessError):    # PathError is an OSError
        return "unknown"
    return proc.stdout.strip() if proc.returncode == 0 and proc.stdout.strip() else "unknown"


def first_log(out, runs):
    """log.lammps of the first stage found in `out` (None if there is none)."""
    for run in runs:
        for mode in plots.MODES:
            log = stage_dir(out, run, mode) / "log.lammps"
            if log.is_file():
                return log
    return None


def preamble(settings, log=None, commit=None):
    """The report's first lines: title; versions of BEDLOAD, of its git commit
    (git_commit() unless given) and of the LAMMPS that wrote `log`; method and settings."""
    commit = git_commit() if commit is None else commit
    lammps = lammps_version(log) if log is not None else None
    return [
        "# BEDLOAD main job: the five Table 1 runs, single and multi",
        "",
        f"BEDLOAD {__version__} (git {commit}) on LAMMPS ({lammps or 'version unknown'}).",
        "",
        "Two-stage method of doc/model.md, section 4 (examples/bedload/in.bedload, "
        "python/bedload/pipeline.py). Settings: " +
        ", ".join(f"{k} = {v}" for k, v in vars(settings).items()) + ".",
    ]


def _markdown_table(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines)


def write_report(out, settings, results=None):
    out = Path(out)
    figures = out / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    # the runs' statistics side by side, one process per core (parsing dominates)
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(min(len(settings.runs), os.cpu_count() or 1)) as pool:
        collected = list(pool.map(collect, [out] * len(settings.runs), settings.runs))
    runs = list(zip(settings.runs, collected))
    runs = [(run, st) for run, st in runs if st.modes]
    made = [
        ("Mean grain velocity just before and just after bed contacts",
         plots.mean_bed_velocities(runs, figures / "mean_bed_velocities.png")),
        ("PDFs of u and v just before (in) and just after (out) bed contacts",
         plots.pdf_grid(runs, ("u_in", "v_in", "u_out", "v_out"),
                        figures / "bed_velocity_pdfs.png",
                        xlabel={q: f"{q} (cm/s)" for q in ("u_in", "v_in", "u_out", "v_out")})),
        ("PDFs of incidence and rebound angles at the bed",
         plots.pdf_grid(runs, ("angle_in", "angle_out"), figures / "angle_pdfs.png",
                        xlabel={"angle_in": "incidence angle (deg)",
                                "angle_out": "rebound angle (deg)"})),
        ("PDFs of hop height and hop length",
         plots.pdf_grid(runs, ("hop_height", "hop_length"), figures / "hop_pdfs.png",
                        scale=HOP_SCALE, xlabel={"hop_height": "hop height / d",
                                                 "hop_length": "hop length / d"})),
        ("Trajectories y(x) of a few grains",
         plots.trajectories(runs, figures / "trajectories.png")),
        ("Existence probability density p(y/d) and mean streamwise grain velocity u_p(y/d)",
         plots.height_profiles(runs, figures / "height_profiles.png")),
        ("PDF of the heights of grain-grain collision points (multi)",
         plots.collision_heights(runs, figures / "collision_heights.png")),
        ("Velocities of two grains across one grain-grain collision (multi)",
         plots.collision_timeseries(runs, figures / "collision_timeseries.png")),
        ("Convergence: change of p(y) and u_p(y) between blocks",
         plots.convergence(runs, figures / "convergence.png", settings.tolerance)),
    ]
    rows = table_rows(runs)
    header = ["run", "tau* (label / from u*)", "N single / multi", "L/d multi",
              "hop length/d s / m", "hop height/d s / m", "u_p (cm/s) s / m",
              "collisions per grain and s", "q_B multi (cm^2/s)", "q_B MPM", "q_B Wong-Parker",
              "simulated s (blocks) s / m", "converged s / m",
              "contact solve: contacts per step / steps over tolerance (multi)"]

    def pair(row, key, fmt):
        return " / ".join(fmt.format(row[f"{m} {key}"]) if f"{m} {key}" in row else "-"
                          for m in plots.MODES)

    body = []
    for row in rows:
        body.append([
            str(row["run"]), f"{row['tau*']:.2f} / {row['tau* (u*)']:.3f}",
            pair(row, "N", "{}"), f"{row.get('multi L/d', float('nan')):.0f}",
            pair(row, "hop length/d", "{:.2f}"), pair(row, "hop height/d", "{:.2f}"),
            pair(row, "u_p", "{:.1f}"), f"{row.get('multi collision rate', float('nan')):.2f}",
            f"{row.get('multi q_B', float('nan')):.2f}", f"{row['q_MPM']:.2f}",
            f"{row['q_WP']:.2f}",
            " / ".join(f"{row[f'{m} simulated s']:.1f} ({row[f'{m} blocks']})"
                       for m in plots.MODES if f"{m} blocks" in row),
            pair(row, "converged", "{}"),
            f"{row.get('multi solve contacts', float('nan')):.2f} / "
            f"{row.get('multi tolerance missed', float('nan')):.0f}"])
    agreement_body = []
    for row in rows:
        for m in plots.MODES:
            a = row.get(f"{m} agreement")
            if not a:
                continue
            agreement_body.append([
                str(row["run"]), m, f"{a['pdf_l1']:.4f}", f"{a.get('pdf_l1_sampling', np.nan):.4f}",
                f"{a['wall_l1_max']:.1e}",
                f"{a['collision_l1']:.1e}" if "collision_l1" in a else "-"])
    text = preamble(settings, first_log(out, settings.runs)) + [
        "",
        "u* is the input of every run (Table 1); tau* is the run's label. The MPM and Wong & "
        "Parker rates, and so the grain count N, use tau* computed from u* "
        "(u*^2/((s-1) g d), 2.5-7.3% above the label: run 2 7.3%, the others 2.5-3.5%); "
        "Eq. 7's step uses the label.",
        "",
        "## Per-run figures",
        "",
        _markdown_table(header, body),
        "",
        "q_B multi = (pi/6) d^3 sum(u_p) / (L W), time-averaged over the multi stage; N was "
        "chosen so that the single stage's mean grain velocity would carry the MPM rate.",
        "",
        "## Online against offline statistics",
        "",
        "p(y) from fix ave/chunk (every 10 steps) against p(y) from the dump frames, on bins "
        "of d/2: L1 distance and the distance expected from the dump's sampling error (batch "
        "means of 10 batches). Wall and collision PDFs: the styles' histograms against the "
        "same events' file (round-off of the printed values only).",
        "",
        _markdown_table(["run", "mode", "p(y) L1", "expected from sampling", "wall PDFs L1 max",
                         "collision heights L1"], agreement_body),
        "",
    ]
    for title, path in made:
        text += [f"## {title}", "", f"![{title}](figures/{Path(path).name})", ""]
    report = out / "report.md"
    report.write_text("\n".join(text))
    return report


def print_table(results, settings, stream=None):
    """A short text table of the main figures of each run (for the terminal)."""
    import sys
    stream = stream or sys.stdout
    for run in settings.runs:
        modes = results.get(run, {})
        if not modes:
            continue
        c = model.case(run)
        s, m = modes.get("single", {}), modes.get("multi", {})
        stream.write(
            f"BEDLOAD run {run} (tau* {c.taustar:.2f}): N {int(s.get('grains', 0))}/"
            f"{int(m.get('grains', 0))}, hop length {s.get('hop_length', np.nan) / c.d:.2f}/"
            f"{m.get('hop_length', np.nan) / c.d:.2f} d, height "
            f"{s.get('hop_height', np.nan) / c.d:.2f}/{m.get('hop_height', np.nan) / c.d:.2f} d, "
            f"u_p {s.get('u_mean', np.nan):.1f}/{m.get('u_mean', np.nan):.1f} cm/s "
            f"(single/multi); collisions {m.get('collision_rate', np.nan):.2f} per grain and s; "
            f"q_B {m.get('q_b', np.nan):.2f} vs MPM {c.mpm_rate():.2f}, Wong-Parker "
            f"{c.wong_parker_rate():.2f} cm^2/s; steps over the overlap tolerance "
            f"{m.get('tolerance_missed', np.nan):.0f}\n")
