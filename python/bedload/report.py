"""The main job's report: one Markdown page with every figure and a table of per-case
figures (bedload.results also writes them as CSV and JSON), from the statistics of each
stage (bedload.collect).

    from bedload import report
    report.write_report("results", settings)   # the page, its figures, the CSV and JSON files
"""

import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from . import __version__, model, plots
from .collect import collect
from .job import job_cases
from .layout import MODES, JobLayout
from .provenance import first_log, git_commit
from .readers import log_version
from .results import table_rows, write_results

HOP_SCALE = {"hop_length": lambda st: st.case.d, "hop_height": lambda st: st.case.d}


def preamble(settings, log=None, commit=None):
    """The report's first lines: title; versions of BEDLOAD, of its git commit
    (git_commit() unless given) and of the LAMMPS that wrote `log`; method and settings."""
    commit = git_commit() if commit is None else commit
    lammps = log_version(log) if log is not None else None
    job = job_cases(settings)
    what = ("the five Table 1 runs" if tuple(settings.runs) == model.RUNS and not settings.cases
            else ", ".join(case.label for case in job))
    shown = {k: v for k, v in vars(settings).items() if k != "cases"}
    shown["cases"] = ", ".join(case.name for case in job)
    return [
        f"# BEDLOAD main job: {what}, single and multi",
        "",
        f"BEDLOAD {__version__} (git {commit}) on LAMMPS ({lammps or 'version unknown'}).",
        "",
        "Two-stage method of doc/model.md, section 4 (examples/bedload/in.bedload, "
        "python/bedload/pipeline.py). Settings: " +
        ", ".join(f"{k} = {v}" for k, v in shown.items()) + ".",
    ]


def cases_table(job):
    """The values of the job's cases (Markdown); each is also its case file."""
    header = ["case", "d (cm)", "sigma/rho", "nu (cm^2/s)", "h (cm)", "u* (cm/s)", "slope",
              "tau* Eq. 7 / from u*", "bed", "e / f", "e_p / f_p", "C_M", "k_s (cm)"]
    body = [[c.label, f"{c.d:g}", f"{c.sigma_rel:g}", f"{c.nu:g}", f"{c.h:g}", f"{c.ustar:.4g}",
             "-" if c.slope is None else f"{c.slope:g}",
             f"{c.taustar:.3g} / {c.taustar_computed:.3f}",
             c.bed + (f" (seed {c.bed_seed})" if c.bed_seed is not None else ""),
             f"{c.e:g} / {c.f:g}", f"{c.e_p:g} / {c.f_p:g}", f"{c.cm:g}", f"{c.ks:g}"]
            for c in job]
    return _markdown_table(header, body)


def _markdown_table(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines)


def write_report(out, settings, results=None, check_events=False):
    """The report page of the job in `out` with its figures, and the CSV and JSON files
    (write_results); returns the page's path. `check_events`: also recompute the wall and
    collision PDFs from the whole event files (bedload.collect.collect_mode), which takes
    most of the report's time."""
    where = JobLayout(out)
    figure = where.figure
    where.figures.mkdir(parents=True, exist_ok=True)
    write_results(out, settings, results)
    job = job_cases(settings)
    # the cases' statistics side by side, one process per core (parsing dominates)
    with ProcessPoolExecutor(min(len(job), os.cpu_count() or 1)) as pool:
        collected = list(pool.map(collect, [where.out] * len(job), job,
                                  [check_events] * len(job)))
    runs = [(case.name, st) for case, st in zip(job, collected) if st.modes]
    made = [
        ("Mean grain velocity just before and just after bed contacts",
         plots.mean_bed_velocities(runs, figure("mean_bed_velocities"))),
        ("PDFs of u and v just before (in) and just after (out) bed contacts",
         plots.pdf_grid(runs, ("u_in", "v_in", "u_out", "v_out"),
                        figure("bed_velocity_pdfs"),
                        xlabel={q: f"{q} (cm/s)" for q in ("u_in", "v_in", "u_out", "v_out")})),
        ("PDFs of incidence and rebound angles at the bed",
         plots.pdf_grid(runs, ("angle_in", "angle_out"), figure("angle_pdfs"),
                        xlabel={"angle_in": "incidence angle (deg)",
                                "angle_out": "rebound angle (deg)"})),
        ("PDFs of hop height and hop length",
         plots.pdf_grid(runs, ("hop_height", "hop_length"), figure("hop_pdfs"),
                        scale=HOP_SCALE, xlabel={"hop_height": "hop height / d",
                                                 "hop_length": "hop length / d"})),
        ("Trajectories y(x) of a few grains",
         plots.trajectories(runs, figure("trajectories"))),
        ("Existence probability density p(y/d) and mean streamwise grain velocity u_p(y/d)",
         plots.height_profiles(runs, figure("height_profiles"))),
        ("PDF of the heights of grain-grain collision points (multi)",
         plots.collision_heights(runs, figure("collision_heights"))),
        ("Velocities of two grains across one grain-grain collision (multi)",
         plots.collision_timeseries(runs, figure("collision_timeseries"))),
        ("Convergence: change of p(y) and u_p(y) between blocks",
         plots.convergence(runs, figure("convergence"), settings.tolerance)),
    ]
    rows = table_rows(runs)
    header = ["case", "tau* (Eq. 7 / from u*)", "N single / multi", "L/d multi",
              "hop length/d s / m", "hop height/d s / m", "u_p (cm/s) s / m",
              "collisions per grain and s", "q_B multi (cm^2/s)", "q_B MPM", "q_B Wong-Parker",
              "simulated s (blocks) s / m", "converged s / m",
              "contact solve: contacts per step / steps over tolerance (multi)"]

    def pair(row, key, fmt):
        return " / ".join(fmt.format(row[f"{m} {key}"]) if f"{m} {key}" in row else "-"
                          for m in MODES)

    body = []
    for row in rows:
        body.append([
            row["case"], f"{row['taustar']:.2f} / {row['taustar_computed']:.3f}",
            pair(row, "grains", "{}"), f"{row.get('multi length_d', float('nan')):.0f}",
            pair(row, "hop_length_d", "{:.2f}"), pair(row, "hop_height_d", "{:.2f}"),
            pair(row, "u_p", "{:.1f}"), f"{row.get('multi collision_rate', float('nan')):.2f}",
            f"{row.get('multi q_b', float('nan')):.2f}", f"{row['q_mpm']:.2f}",
            f"{row['q_wong_parker']:.2f}",
            " / ".join(f"{row[f'{m} simulated_s']:.1f} ({row[f'{m} blocks']})"
                       for m in MODES if f"{m} blocks" in row),
            " / ".join("yes" if row[f"{m} converged"] else "no"
                       for m in MODES if f"{m} converged" in row),
            f"{row.get('multi solve_contacts_mean', float('nan')):.2f} / "
            f"{row.get('multi tolerance_missed', float('nan')):.0f}"])
    agreement_body = []
    for row in rows:
        for m in MODES:
            a = row.get(f"{m} agreement")
            if not a:
                continue
            agreement_body.append([
                row["case"], m, f"{a['pdf_l1']:.4f}", f"{a.get('pdf_l1_sampling', np.nan):.4f}",
                f"{a['wall_l1_max']:.1e}" if "wall_l1_max" in a else "-",
                f"{a['collision_l1']:.1e}" if "collision_l1" in a else "-"])
    text = preamble(settings, first_log(out, job)) + [
        "",
        "u* is the input of every case (Table 1: the table's); tau* is a Table 1 run's label, "
        "or the case's taustar (default: from u*). The MPM and Wong & Parker rates, and so "
        "the grain count N, use tau* computed from u* (u*^2/((s-1) g d); for Table 1, 2.5-7.3% "
        "above the label: run 2 7.3%, the others 2.5-3.5%); Eq. 7's step uses the label.",
        "",
        "## Cases",
        "",
        cases_table(job),
        "",
        f"Each case is also OUT/NAME/{JobLayout.CASE_FILE} (`bedload run --case` runs it "
        "again).",
        "",
        "## Per-run figures",
        "",
        f"The same figures per case and mode, with every value of the case: "
        f"{JobLayout.results_csv.name}, {JobLayout.results_json.name}.",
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
        "same events' file (round-off of the printed values only), where the report was "
        "written with `bedload report --check-events` (\"-\" otherwise: re-reading the event "
        "files takes most of the report's time, and the tests check this agreement).",
        "",
        _markdown_table(["case", "mode", "p(y) L1", "expected from sampling", "wall PDFs L1 max",
                         "collision heights L1"], agreement_body),
        "",
    ]
    for title, path in made:
        link = Path(path).relative_to(where.out).as_posix()
        text += [f"## {title}", "", f"![{title}]({link})", ""]
    report = where.report
    report.write_text("\n".join(text))
    return report


def print_table(results, settings, stream=None):
    """A short text table of the main figures of each case (for the terminal)."""
    import sys
    stream = stream or sys.stdout
    for c in job_cases(settings):
        modes = results.get(c.name, {})
        if not modes:
            continue
        s, m = modes.get("single", {}), modes.get("multi", {})
        stream.write(
            f"BEDLOAD {c.label} (tau* {c.taustar:.2f}): N {int(s.get('grains', 0))}/"
            f"{int(m.get('grains', 0))}, hop length {s.get('hop_length', np.nan) / c.d:.2f}/"
            f"{m.get('hop_length', np.nan) / c.d:.2f} d, height "
            f"{s.get('hop_height', np.nan) / c.d:.2f}/{m.get('hop_height', np.nan) / c.d:.2f} d, "
            f"u_p {s.get('u_mean', np.nan):.1f}/{m.get('u_mean', np.nan):.1f} cm/s "
            f"(single/multi); collisions {m.get('collision_rate', np.nan):.2f} per grain and s; "
            f"q_B {m.get('q_b', np.nan):.2f} vs MPM {c.mpm_rate():.2f}, Wong-Parker "
            f"{c.wong_parker_rate():.2f} cm^2/s; steps over the overlap tolerance "
            f"{m.get('tolerance_missed', np.nan):.0f}\n")
