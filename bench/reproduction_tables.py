#!/usr/bin/env python3
"""The tables of doc/reproduction.md: for each figure of the paper (doc/model.md, section
6), the statistics that decide its stated trend, single and multi side by side for the
five runs of a main job, from its files (bedload.reproduction, the package's sampling).

Usage: PYTHONPATH=python /usr/bin/python3 bench/reproduction_tables.py --job results
       [--runs 1 2 3 4 5] [--json FILE]
Prints Markdown; --json also writes every figure's statistics.
"""

import argparse
import json
import math
from pathlib import Path


from bedload import model, reproduction  # noqa: E402
from bedload.layout import JobLayout  # noqa: E402
from bedload.results import plain  # noqa: E402

MODES = ("single", "multi")
# (figure, [(section, key, label, format)])
FIGURES = (
    ("Mean grain velocity just before and after bed contacts (cm/s)", [
        ("contacts", "u_in", "u before", ".1f"), ("contacts", "v_in", "v before", ".1f"),
        ("contacts", "u_out", "u after", ".1f"), ("contacts", "v_out", "v after", ".1f"),
        ("contacts", "v_ratio", "-<v after>/<v before>", ".3f")]),
    ("Spread of the velocity PDFs at bed contacts: standard deviations (cm/s)", [
        ("contacts", "u_in_std", "u before", ".1f"), ("contacts", "v_in_std", "v before", ".1f"),
        ("contacts", "u_out_std", "u after", ".1f"), ("contacts", "v_out_std", "v after", ".1f")]),
    ("Incidence and rebound angles (degrees)", [
        ("contacts", "angle_in", "incidence: mean", ".1f"),
        ("contacts", "angle_in_std", "incidence: std", ".1f"),
        ("contacts", "angle_out", "rebound: mean", ".1f"),
        ("contacts", "angle_out_std", "rebound: std", ".1f"),
        ("contacts", "rest_share", "share of contacts that end at rest", ".3f")]),
    ("Hop length and height (d; height of the centre above the bed plane)", [
        ("hops", "length_d", "length: mean", ".2f"),
        ("hops", "length_median_d", "length: median", ".2f"),
        ("hops", "length_std_d", "length: std", ".2f"),
        ("hops", "bounce_share", "share of hops shorter than 1 d", ".3f"),
        ("hops", "height_d", "height: mean", ".2f"),
        ("hops", "height_median_d", "height: median", ".2f"),
        ("hops", "height_std_d", "height: std", ".2f"),
        ("hops", "saltation_share", "share of hops above 1.5 d (saltations)", ".3f"),
        ("hops", "velocity", "hop velocity: length / duration (cm/s)", ".1f")]),
    ("Existence probability density p(y/d) (heights above the bed plane, d)", [
        ("profile", "peak_y_d", "maximum at", ".2f"),
        ("profile", "peak_pdf_d", "maximum value", ".2f"),
        ("profile", "mean_d", "mean height", ".2f"),
        ("profile", "std_d", "standard deviation", ".2f"),
        ("profile", "skewness", "skewness", ".2f"),
        ("profile", "upper_peak_y_d", "maximum above 1.5 d at", ".2f")]),
    ("Heights of grain-grain collision points (d above the bed plane; multi)", [
        ("collisions", "height_d", "mean", ".2f"),
        ("collisions", "height_mode_d", "PDF maximum", ".2f"),
        ("collisions", "height_std_d", "std", ".2f"),
        ("summary", "collision_rate", "collisions per grain and s", ".2f")]),
    ("Mean streamwise grain velocity profile u_p(y)", [
        ("velocity_profile", "u_p_1.5d", "u_p at 1.5 d (cm/s)", ".1f"),
        ("velocity_profile", "u_p_over_U_1.5d", "u_p / U at 1.5 d", ".3f"),
        ("velocity_profile", "u_p_3d", "u_p at 3 d (cm/s)", ".1f"),
        ("velocity_profile", "u_p_over_U_3d", "u_p / U at 3 d", ".3f"),
        ("velocity_profile", "u_p_mean", "grain-weighted mean (cm/s)", ".1f")]),
    ("Across one grain-grain collision: the grain faster streamwise before it (multi)", [
        ("collisions", "faster_du", "mean change of u (cm/s)", ".1f"),
        ("collisions", "faster_dv", "mean change of v (cm/s)", ".1f"),
        ("collisions", "faster_dv_up_share", "share kicked upward", ".3f")]),
)


def job_figures(job, runs, sampling=reproduction.Sampling()):
    """{run: {mode: figures}} of a main job's stages."""
    found = {}
    for run in runs:
        case = model.case(run)
        for mode in MODES:
            folder = JobLayout(job).stage(case, mode).folder
            if (folder / "summary.txt").exists():
                found.setdefault(run, {})[mode] = reproduction.stage_figures(folder, case,
                                                                             sampling)
    return found


def _text(value, fmt):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    return format(value, fmt)


def tables(found, runs):
    lines = []
    header = "| | " + " | ".join(f"run {r} s | run {r} m" for r in runs) + " |"
    for title, rows in FIGURES:
        lines += [f"**{title}**", "", header, "|---|" + "---|" * (2 * len(runs))]
        for section, key, label, fmt in rows:
            cells = []
            for r in runs:
                for mode in MODES:
                    fig = found.get(r, {}).get(mode, {})
                    value = fig.get(section, {}).get(key)
                    if key == "upper_peak_y_d" and fig:
                        # NaN: p(y) only falls above the bed layer
                        value = "none" if value is None or not math.isfinite(value) else value
                    cells.append(value if isinstance(value, str) else _text(value, fmt))
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--job", required=True)
    parser.add_argument("--runs", type=int, nargs="+", default=list(model.RUNS),
                        choices=model.RUNS)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    found = job_figures(args.job, args.runs)
    if not found:
        parser.error(f"no finished stage in {args.job}")
    print(tables(found, args.runs))
    if args.json:
        Path(args.json).write_text(json.dumps(plain(found), indent=1) + "\n")


if __name__ == "__main__":
    main()
