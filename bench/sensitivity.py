#!/usr/bin/env python3
"""Sensitivity of the main job's statistics to the assumptions the paper leaves open
(doc/reproduction.md, "Sensitivity"): each variant reruns both stages of the Table 1 runs at
the Eq. 7 step, with the main job's grain counts, for a fixed number of blocks (the same
simulated time for every variant, no convergence stop), and the figures of every stage are
those of bedload.reproduction.

Variants (VARIANTS): the package's defaults (baseline); another seed (the sampling noise
every other change is measured against); the log law's datum 0.25 d above the bed plane
(the zero-plane of flow over a layer of spheres, about a quarter diameter below their
crest); k_s = 2 d; the slice thickness W = d instead of the default pi d / 2 (N = n L W:
one grain's thickness, the package's default before issue 16); N from the MPM rate of the
table's tau* label instead of u*^2/((s-1) g d); the rest threshold of fix bedload/wall at a lift of 0.1% and 10% of d
(rest auto: 1%). A variant that changes the single stage reruns it and starts its multi
stage from its own p(y) and u_p; the W and label variants change only N and rerun the multi
stage from the baseline's single stage.

The baseline and the seed variant trace --traced grains every step for --trace-time s, for
the sampling choices that need step-end velocities; on them every choice of
bedload.reproduction.Sampling is evaluated offline, from the same files.

Writes OUT/figures.json (variant -> run -> mode -> figures, and the sampling choices of the
baseline and seed runs) and OUT/sensitivity.md (the tables of doc/reproduction.md: each
statistic's baseline value and its change under every variant and choice, with the seed
variant's change for scale). The event and dump files of each stage are deleted once its
figures are computed unless --keep-files.

Usage: PYTHONPATH=python /usr/bin/python3 bench/sensitivity.py [--runs 1 2 3 4 5]
       [--variants ...] [--blocks 10] [--grains 5000] [--single-grains 2000]
       [--traced 500] [--trace-time 3] [--jobs 2] [--out bench/results/sensitivity]
       [--report-only]
"""

import argparse
import json
import math
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path


REPO = Path(__file__).resolve().parents[1]
# bedload from python/: run as PYTHONPATH=python /usr/bin/python3 bench/sensitivity.py

from bedload import model, pipeline, reproduction  # noqa: E402
from bedload.job import Settings  # noqa: E402
from bedload.layout import RunLayout, gz, stage_dir  # noqa: E402
from bedload.progress import Progress  # noqa: E402
from bedload import readers  # noqa: E402
from bedload.results import plain  # noqa: E402

DEFAULT_OUT = REPO / "bench" / "results" / "sensitivity"


def _rest_at_lift(lift):
    """The rest threshold (cm/s) of a rebound that would lift the grain by `lift` d."""
    return lambda case: reproduction.rest_speed(case) * math.sqrt(lift / reproduction.REST_LIFT)


@dataclass(frozen=True)
class Variant:
    """One assumption changed: its description, the changes of the case (field: function
    of the case), in.bedload variables (value or function of the case), for the multi-only
    variants the tau* of the MPM rate that sets N (function of the case), and whether the
    single stage is rerun (False: the multi stage starts from the baseline's)."""
    what: str
    case: dict = field(default_factory=dict)
    variables: dict = field(default_factory=dict)
    taustar: object = None
    single: bool = True


VARIANTS = {
    "baseline": Variant("the package's defaults"),
    "seed": Variant("another seed (sampling noise)"),
    "datum_0.25d": Variant("log-law datum 0.25 d above the bed plane",
                           case={"datum": lambda c: 0.25 * c.d}),
    "ks_2d": Variant("k_s = 2 d", case={"ks": lambda c: 2.0 * c.d}),
    "width_d": Variant("slice thickness W = d", case={"width": lambda c: c.d}, single=False),
    "taustar_label": Variant("N from the MPM rate of the table's tau* label",
                             taustar=lambda c: c.taustar, single=False),
    "rest_lift_0.001d": Variant("rest threshold: a lift of 0.1% of d",
                                variables={"bed_rest": _rest_at_lift(0.001)}),
    "rest_lift_0.1d": Variant("rest threshold: a lift of 10% of d",
                              variables={"bed_rest": _rest_at_lift(0.1)}),
}
TRACED_VARIANTS = ("baseline", "seed")
# the sampling choices evaluated on the traced variants (name: Sampling)
SAMPLINGS = {
    "package": reproduction.Sampling(),
    "contacts_no_rest": reproduction.Sampling(contacts="no_rest"),
    "contacts_airborne": reproduction.Sampling(contacts="airborne"),
    "velocities_step_ends": reproduction.Sampling(velocities="step_ends"),
    "profile_moving": reproduction.Sampling(profile_grains="moving"),
    "origin_crest": reproduction.Sampling(origin="crest"),
    "hops_saltations": reproduction.Sampling(hops="saltations"),
}
# the statistics of the tables: (section, key, label, scale)
STATISTICS = (
    ("hops", "length_d", "mean hop length (d)"),
    ("hops", "height_d", "mean hop height (d)"),
    ("summary", "u_mean", "mean grain velocity u_p (cm/s)"),
    ("contacts", "v_ratio", "-<v_out>/<v_in> at the bed"),
    ("contacts", "angle_in", "mean incidence angle (deg)"),
    ("hops", "bounce_share", "share of hops shorter than 1 d"),
    ("hops", "velocity", "hop velocity: length / duration (cm/s)"),
    ("profile", "peak_y_d", "p(y) maximum at (d)"),
    ("profile", "upper_peak_y_d", "p(y) maximum above 1.5 d at (d)"),
    ("profile", "mean_d", "mean height (d)"),
    ("profile", "std_d", "p(y) width: standard deviation (d)"),
    ("summary", "collision_rate", "collisions per grain and s"),
    ("control_volume", "grains_per_d", "grains per d of bed, n W d (multi)"),
    ("summary", "q_b", "q_B (cm^2/s)"),
)


def variant_case(case, name):
    changes = {key: value(case) for key, value in VARIANTS[name].case.items()}
    return replace(case, **changes)


def variant_variables(case, name):
    return {key: value(case) if callable(value) else value
            for key, value in VARIANTS[name].variables.items()}


HEAVY = ("wall_events", "collision_events", "dump", "trace")


def drop_heavy_files(directory):
    files = RunLayout(directory)
    for name in HEAVY:
        path = getattr(files, name)
        for candidate in (path, gz(path)):
            if candidate.exists():
                candidate.unlink()


def stage_figures(directory, case, name, bed_rest):
    samplings = SAMPLINGS if name in TRACED_VARIANTS else {"package": SAMPLINGS["package"]}
    data = reproduction.StageData(directory)    # each file read once for every sampling
    return {label: plain(reproduction.stage_figures(data, case, sampling, bed_rest))
            for label, sampling in samplings.items()}


def run_variant(name, base_case, settings, out, progress, keep, baseline_single=None):
    """Both stages (or the multi stage) of one variant of one run: {mode: figures}."""
    case = variant_case(base_case, name)
    extra = variant_variables(case, name)
    bed_rest = extra.get("bed_rest", "auto")
    where = out / name
    figures = {}
    taustar_of, single_rerun = VARIANTS[name].taustar, VARIANTS[name].single
    if single_rerun:
        job = pipeline.make_job(case, "single", settings, where,
                                dict(extra, grains=settings.single_grains,
                                     length=settings.single_length))
        single_summary = pipeline.run_job(job, settings, progress)
        single_dir = job.directory
    else:
        single_summary, single_dir = baseline_single
    init = pipeline.write_multi_start(case, settings, where, single_summary,
                                      taustar=taustar_of(case) if taustar_of else None,
                                      single_dir=single_dir)
    job = pipeline.make_job(case, "multi", settings, where, dict(extra, init=str(init)))
    pipeline.run_job(job, settings, progress)
    if single_rerun:
        figures["single"] = stage_figures(single_dir, case, name, bed_rest)
        if not keep:
            drop_heavy_files(single_dir)
    figures["multi"] = stage_figures(job.directory, case, name, bed_rest)
    if not keep:
        drop_heavy_files(job.directory)
    return figures, (single_summary, single_dir)


def run_study(args):
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    base = Settings(single_grains=args.single_grains, grains=args.grains, blocks=args.blocks,
                    spinup=args.spinup, tolerance=1e-12, dump_time=args.dump_time,
                    jobs=args.jobs)
    traced = replace(base, traced=args.traced, trace_time=args.trace_time)
    figures_path = out / "figures.json"
    results = json.loads(figures_path.read_text()) if figures_path.exists() else {}
    results.setdefault("settings", {})
    results["settings"].update({k: v for k, v in asdict(base).items()
                                if k not in ("runs", "cases")},
                               traced=args.traced, trace_time=args.trace_time)
    results.setdefault("variants", {})
    names = [n for n in VARIANTS if n in args.variants]
    if any(not VARIANTS[n].single for n in names) and "baseline" not in names:
        for run in args.runs:
            if not (out / "baseline" / f"run{run}" / "single" / "summary.txt").exists():
                sys.exit("bench/sensitivity.py: the W and label variants start from the "
                         "baseline's single stage: run the baseline too")

    def one_run(run):
        case = model.case(run)
        baseline_single = None
        for name in names:
            settings = traced if name in TRACED_VARIANTS else base
            if name != "baseline" and not VARIANTS[name].single and baseline_single is None:
                directory = stage_dir(out / "baseline", case, "single")
                baseline_single = (readers.read_summary(RunLayout(directory).summary),
                                   directory)
            if name == "seed":
                settings = replace(settings, seed=settings.seed + 1000)
            figures, single = run_variant(name, case, settings, out, progress, args.keep_files,
                                          baseline_single)
            if name == "baseline":
                baseline_single = single
            results["variants"].setdefault(name, {})[str(run)] = figures

    with Progress(sys.stderr, 30.0) as progress, \
            ThreadPoolExecutor(args.jobs or os.cpu_count() or 1) as pool:
        progress.expected = sum((2 if VARIANTS[n].single else 1) for n in names) * len(args.runs)
        # heaviest first (run 5: the smallest Eq. 7 step)
        futures = [pool.submit(one_run, run) for run in sorted(args.runs, reverse=True)]
        for future in futures:
            future.result()
    figures_path.write_text(json.dumps(results, indent=1) + "\n")
    return results


def refigure(args):
    """Recompute every stage's figures from the files the study kept (--keep-files): after
    a change of bedload.reproduction, without rerunning LAMMPS."""
    out = Path(args.out).resolve()
    results = json.loads((out / "figures.json").read_text())
    for name in (n for n in VARIANTS if n in args.variants):
        for run in args.runs:
            case = variant_case(model.case(run), name)
            bed_rest = variant_variables(case, name).get("bed_rest", "auto")
            for mode in ("single", "multi"):
                folder = stage_dir(out / name, case, mode)
                if not (folder / "summary.txt").exists():
                    continue
                if not gz(RunLayout(folder).wall_events).exists():
                    sys.exit(f"bench/sensitivity.py: {folder} has no event file: rerun with "
                             "--keep-files")
                results["variants"].setdefault(name, {}).setdefault(str(run), {})[mode] = \
                    stage_figures(folder, case, name, bed_rest)
    (out / "figures.json").write_text(json.dumps(results, indent=1) + "\n")
    return results


# -- the tables ------------------------------------------------------------------------------

def value_of(figures, section, key):
    if figures is None:
        return None
    return figures.get(section, {}).get(key)


def change_text(value, base):
    if value is None or base is None:
        return ""
    if base == 0:
        return "" if value == 0 else f"{value:+.3g}"
    return f"{100.0 * (value / base - 1.0):+.1f}%"


def tables(results, runs):
    """Markdown: one table per statistic, rows the variants (change against the baseline in
    %) and the baseline's sampling choices, columns run R single / multi."""
    variants = results["variants"]
    base = variants.get("baseline", {})
    lines = []
    header = "| | " + " | ".join(f"run {r} s | run {r} m" for r in runs) + " |"
    rule = "|---|" + "---|" * (2 * len(runs))
    for section, key, label in STATISTICS:
        lines += [f"**{label}**", "", header, rule]

        def cell(run, mode, name, sampling="package"):
            fig = variants.get(name, {}).get(str(run), {}).get(mode, {}).get(sampling)
            # a variant against the baseline sampled alike: the seed rows give each sampling's
            # own noise; step-end velocities against the same contacts interpolated
            ref = base.get(str(run), {}).get(mode, {}).get(
                sampling if name == "seed" else "package")
            if fig is None:
                return ""
            value, reference = value_of(fig, section, key), value_of(ref, section, key)
            if sampling == "velocities_step_ends" and section == "contacts" and name != "seed":
                reference = fig["contacts"].get("paired", {}).get(key)
            if name == "baseline" and sampling == "package":
                return "" if value is None else f"{value:.4g}"
            return change_text(value, reference)

        rows = [("baseline (value)", "baseline", "package")]
        rows += [(f"{name}: {VARIANTS[name].what}", name, "package") for name in VARIANTS
                 if name != "baseline" and name in variants]
        rows += [(f"sampling {label_}", "baseline", label_) for label_ in SAMPLINGS
                 if label_ != "package"]
        rows += [(f"seed, sampling {label_}", "seed", label_) for label_ in SAMPLINGS
                 if label_ != "package" and "seed" in variants]
        moved = set()    # the sampling choices that change this statistic
        for text, name, sampling in rows:
            if name == "seed" and sampling != "package" and sampling not in moved:
                continue
            cells = [cell(r, m, name, sampling) for r in runs for m in ("single", "multi")]
            if any(c and c not in ("+0.0%", "-0.0%") for c in cells):
                lines.append(f"| {text} | " + " | ".join(cells) + " |")
                if name == "baseline":
                    moved.add(sampling)
        lines.append("")
    return "\n".join(lines)


MATRIX = (("hops", "length_d", "hop length"), ("hops", "height_d", "hop height"),
          ("summary", "u_mean", "u_p"), ("contacts", "v_ratio", "-v_out/v_in"),
          ("contacts", "angle_in", "incidence"), ("profile", "peak_y_d", "p(y) max at"),
          ("profile", "mean_d", "mean height"), ("profile", "std_d", "p(y) width"),
          ("summary", "collision_rate", "collision rate"), ("summary", "q_b", "q_B"))


def changes(results, name, sampling, section, key, runs):
    """The relative changes (%) of one statistic under one variant or sampling choice, over
    the runs and modes that have it (the seed variant against the baseline sampled alike;
    step-end velocities against the same contacts interpolated)."""
    variants = results["variants"]
    found = []
    for run in runs:
        for mode in ("single", "multi"):
            fig = variants.get(name, {}).get(str(run), {}).get(mode, {}).get(sampling)
            ref = variants.get("baseline", {}).get(str(run), {}).get(mode, {}).get(
                sampling if name == "seed" else "package")
            if not fig or not ref:
                continue
            value, base = value_of(fig, section, key), value_of(ref, section, key)
            if sampling == "velocities_step_ends" and section == "contacts" and name != "seed":
                base = fig["contacts"].get("paired", {}).get(key)
            if value is None or base in (None, 0):
                continue
            found.append(100.0 * (value / base - 1.0))
    return found


def matrix(results, runs):
    """Markdown: rows the variants and sampling choices, columns the main statistics; each
    cell the range of the change (%) over the runs and modes, bold where it exceeds three
    times the seed variant's largest change of that statistic (under the same sampling)."""
    names = [n for n in VARIANTS if n != "baseline" and n in results["variants"]]
    rows = [(n, "package", f"{n}: {VARIANTS[n].what}") for n in names]
    rows += [("baseline", label, f"sampling: {label}") for label in SAMPLINGS if label != "package"]
    header = "| | " + " | ".join(label for _, _, label in MATRIX) + " |"
    lines = [header, "|---|" + "---|" * len(MATRIX)]
    for name, sampling, text in rows:
        cells = []
        for section, key, _ in MATRIX:
            found = changes(results, name, sampling, section, key, runs)
            if not found or max(abs(c) for c in found) < 0.05:
                cells.append("")
                continue
            noise = changes(results, "seed", sampling, section, key, runs)
            digits = 1 if max(abs(c) for c in found) < 10 else 0
            cell = f"{min(found):+.{digits}f} to {max(found):+.{digits}f}" if len(found) > 1 \
                else f"{found[0]:+.{digits}f}"
            if name != "seed" and noise and max(abs(c) for c in found) > 3 * max(
                    abs(c) for c in noise):
                cell = f"**{cell}**"
            cells.append(cell)
        lines.append(f"| {text} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_tables(results, out, runs):
    settings = results.get("settings", {})
    text = ["# Sensitivity of the main job's statistics (bench/sensitivity.py)", "",
            f"Runs {', '.join(map(str, runs))} of Table 1 at the Eq. 7 step; "
            f"{settings.get('single_grains')} single / {settings.get('grains')} multi grains; "
            f"{settings.get('spinup')} s spin-up and {settings.get('blocks')} blocks of "
            f"{settings.get('block')} s for every stage; the baseline and seed runs trace "
            f"{settings.get('traced')} grains every step for {settings.get('trace_time')} s "
            "(step-end velocities). Each cell: the baseline's value, or the change against it. "
            "Sampling rows evaluate another choice of bedload.reproduction.Sampling on the "
            "baseline's (or the seed run's) own files; the seed rows give the noise.", "",
            "## Which choice moves which statistic (change in %, range over runs and modes; "
            "bold: above 3x the seed's largest change)", "", matrix(results, runs),
            "## Each statistic", "", tables(results, runs)]
    (Path(out) / "sensitivity.md").write_text("\n".join(text))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, nargs="+", default=list(model.RUNS),
                        choices=model.RUNS)
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    parser.add_argument("--blocks", type=int, default=10)
    parser.add_argument("--spinup", type=float, default=1.0)
    parser.add_argument("--grains", type=int, default=5000)
    parser.add_argument("--single-grains", type=int, default=2000)
    parser.add_argument("--dump-time", type=float, default=0.1)
    parser.add_argument("--traced", type=int, default=500)
    parser.add_argument("--trace-time", type=float, default=3.0)
    parser.add_argument("--jobs", type=int, default=0)
    parser.add_argument("--out", default=str(DEFAULT_OUT))
    parser.add_argument("--keep-files", action="store_true",
                        help="keep every stage's event and dump files")
    parser.add_argument("--report-only", action="store_true",
                        help="rewrite sensitivity.md from OUT/figures.json")
    parser.add_argument("--refigure", action="store_true",
                        help="recompute the figures from the files kept by --keep-files")
    args = parser.parse_args(argv)
    if args.report_only:
        results = json.loads((Path(args.out) / "figures.json").read_text())
    elif args.refigure:
        results = refigure(args)
    else:
        results = run_study(args)
    # the tables of every run in figures.json (it keeps the runs of earlier invocations)
    runs = sorted({int(run) for variant in results["variants"].values() for run in variant})
    write_tables(results, args.out, runs)
    print(f"bench/sensitivity.py: wrote {Path(args.out) / 'sensitivity.md'}")


if __name__ == "__main__":
    main()
