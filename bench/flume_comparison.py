#!/usr/bin/env python3
"""The main job's five runs against measured saltation (doc/reproduction.md, "Against
measured saltation"): hop length, hop height and grain velocity against the transport
stage T = tau*/tau*_c - 1 (tau*_c = 0.03, Sklar & Dietrich's), one figure per quantity,
with the fits of bedload.measured drawn over the range of T the five runs span.

* Hop length: the wall's mean hop length (contact to contact), single and multi.
* Hop height: the flume data measure it from different origins, so each run's marker is
  the centre's height above the crest of the bed grains (the package's height above the
  bed plane less d/2), with a bar from the grain's bottom above the crest (less d) to the
  centre above the bed plane.
* Velocity: the mean velocity of a hop (mean hop length / mean hop duration), what the
  flume fits measure; the time mean of all grains' u (u_p, resting grains included) as
  small markers.

tau* is u*^2/((s-1) g d) of the table's u* (the flow the grains feel). Writes
OUT/flume_hop_length.png, flume_hop_height.png, flume_velocity.png and prints (or writes,
--table FILE) a Markdown table of the package's values and the fits at each run's stage.

Usage: PYTHONPATH=python /usr/bin/python3 bench/flume_comparison.py --job results
       [--out doc/figures] [--table FILE]
"""

import argparse
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from bedload import measured, model, reproduction  # noqa: E402
from bedload.layout import JobLayout  # noqa: E402
from bedload import readers  # noqa: E402

MODES = ("single", "multi")
MARKERS = {"single": "o", "multi": "s"}
COLOURS = {"single": "tab:blue", "multi": "tab:red"}
SHIFT = {"single": 0.96, "multi": 1.04}    # the two modes side by side on the log T axis
TAUSTAR_C_BAND = (0.03, 0.06)    # thresholds drawn for the fits in u* - u*_c


def run_values(job, runs=model.RUNS, saltations=True):
    """{run: {"stage": T, "taustar": tau*, mode: {hop_length_d, hop_height_d, hop_velocity,
    u_p (in sqrt((s-1) g d)), and with `saltations` the same of the saltations alone
    (salt_length_d, salt_height_d, salt_velocity; bedload.reproduction)}}} from the stages'
    files in `job`."""
    values = {}
    for run in runs:
        case = model.case(run)
        scale = measured.velocity_scale(case)
        entry = {"taustar": case.taustar_computed,
                 "stage": measured.transport_stage(case.taustar_computed)}
        for mode in MODES:
            path = JobLayout(job).stage(case, mode).summary
            if not path.exists():
                continue
            s = readers.read_summary(path)
            entry[mode] = {"hop_length_d": s["hop_length"] / case.d,
                           "hop_height_d": s["hop_height"] / case.d,
                           "hop_velocity": s["hop_length"] / s["hop_duration"] / scale,
                           "u_p": s["u_mean"] / scale}
            if saltations:
                # the hops a flume observer counts: the grain's bottom d/2 above the crest
                _, hops = reproduction.StageData(path.parent).wall_events
                salt = reproduction.hop_figures(hops, case,
                                                reproduction.Sampling(hops="saltations"))
                entry[mode].update(salt_length_d=salt["length_d"], salt_height_d=salt["height_d"],
                                   salt_velocity=salt["velocity"] / scale,
                                   salt_share=salt["saltation_share"])
        values[run] = entry
    return values


def _axes(title, ylabel):
    figure = Figure(figsize=(5.4, 4.2))
    axes = figure.add_subplot()
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel(r"transport stage $T = \tau^*/\tau^*_c - 1$ ($\tau^*_c$ = 0.03)")
    axes.set_ylabel(ylabel)
    axes.set_title(title, fontsize=10)
    return figure, axes


def _label_runs(axes, values, key, mode="single"):
    for run, entry in values.items():
        if mode in entry:
            axes.annotate(str(run), (entry["stage"], entry[mode][key]), textcoords="offset points",
                          xytext=(5, -10), fontsize=7)


def _saltations(axes, values, mode, key, shift=0.0):
    """The saltations alone (hops above 1.5 d): hollow markers of the mode."""
    pts = [(v["stage"] * SHIFT[mode], v[mode][key] + shift) for v in values.values()
           if mode in v and key in v[mode]]
    if pts:
        axes.plot(*zip(*pts), MARKERS[mode], color=COLOURS[mode], mfc="white", ms=7,
                  label=f"BEDLOAD {mode}: saltations only")


def figures(values, out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stages = np.array([v["stage"] for v in values.values()])
    grid = np.geomspace(stages.min() / 1.5, stages.max() * 1.5, 100)
    sd = measured.sklar_dietrich(grid)
    written = []

    figure, axes = _axes("Hop length", r"mean hop length $L_s/d$")
    axes.plot(grid, sd["hop_length_d"], "k-", label="Sklar & Dietrich 2004 fit")
    for mode in MODES:
        pts = [(v["stage"] * SHIFT[mode], v[mode]["hop_length_d"]) for v in values.values()
               if mode in v]
        axes.plot(*zip(*pts), MARKERS[mode], color=COLOURS[mode], label=f"BEDLOAD {mode}")
        _saltations(axes, values, mode, "salt_length_d")
    _label_runs(axes, values, "hop_length_d")
    axes.legend(fontsize=8)
    written.append(out / "flume_hop_length.png")
    figure.savefig(written[-1], dpi=110, bbox_inches="tight")

    figure, axes = _axes("Hop height", r"hop height $H_s/d$")
    axes.plot(grid, sd["hop_height_d"], "k-", label="Sklar & Dietrich 2004 fit")
    for mode in MODES:
        for v in values.values():
            if mode not in v:
                continue
            h = v[mode]["hop_height_d"]
            axes.errorbar([v["stage"] * SHIFT[mode]], [h - 0.5], yerr=[[0.5], [0.5]],
                          fmt=MARKERS[mode], color=COLOURS[mode], capsize=2, ms=5)
        _saltations(axes, values, mode, "salt_height_d", -0.5)
        axes.plot([], [], MARKERS[mode], color=COLOURS[mode],
                  label=f"BEDLOAD {mode}: centre above crest\n(bar: bottom above crest to "
                        "centre above bed plane)" if mode == "single" else f"BEDLOAD {mode}")
    axes.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.15))
    written.append(out / "flume_hop_height.png")
    figure.savefig(written[-1], dpi=110, bbox_inches="tight")

    figure, axes = _axes("Grain velocity", r"velocity / $\sqrt{(s-1)\,g\,d}$")
    axes.plot(grid, sd["velocity"], "k-", label="Sklar & Dietrich 2004 fit")
    taustar = measured.SKLAR_DIETRICH_TAUSTAR_C * (1 + grid)
    for law, style, name in ((measured.fernandez_luque_van_beek, "--",
                              "Fernandez Luque & van Beek 1976"),):
        for k, c in enumerate(TAUSTAR_C_BAND):
            curve = np.array([law(t, c) for t in taustar])
            curve[curve <= 0] = np.nan
            axes.plot(grid, curve, style, color="0.4" if k else "0.1",
                      label=f"{name}, " + rf"$\tau^*_c$ = {c:g}")
    for mode in MODES:
        pts = [(v["stage"] * SHIFT[mode], v[mode]["hop_velocity"]) for v in values.values()
               if mode in v]
        axes.plot(*zip(*pts), MARKERS[mode], color=COLOURS[mode],
                  label=f"BEDLOAD {mode}: hop length / hop duration")
        _saltations(axes, values, mode, "salt_velocity")
        pts = [(v["stage"] * SHIFT[mode] ** 3, v[mode]["u_p"]) for v in values.values()
               if mode in v]
        axes.plot(*zip(*pts), MARKERS[mode], color=COLOURS[mode], ms=4, mfc="none",
                  label=f"BEDLOAD {mode}: u_p (all grains)")
    axes.legend(fontsize=6, loc="upper left")
    written.append(out / "flume_velocity.png")
    figure.savefig(written[-1], dpi=110, bbox_inches="tight")
    return written


def table(values):
    """Markdown: per run, T, the package's single / multi values (all hops, and in brackets
    the saltations alone where computed) and the fits there."""
    lines = ["| run | tau* | T | L_s/d s / m (saltations) | S&D | H_s/d above crest s / m "
             "(saltations) | S&D | velocity s / m (saltations) | S&D | FLvB, tau*_c 0.03-0.06 |",
             "|---|---|---|---|---|---|---|---|---|---|"]

    def pair(v, key, salt, shift=0.0, fmt=".1f"):
        s, m = v["single"], v["multi"]
        text = f"{s[key] + shift:{fmt}} / {m[key] + shift:{fmt}}"
        if salt in s and salt in m:
            text += f" ({s[salt] + shift:{fmt}} / {m[salt] + shift:{fmt}})"
        return text

    for run, v in values.items():
        if not all(mode in v for mode in MODES):
            continue
        sd = measured.sklar_dietrich(v["stage"])
        flvb = [measured.fernandez_luque_van_beek(v["taustar"], c) for c in TAUSTAR_C_BAND]
        lines.append(
            f"| {run} | {v['taustar']:.3f} | {v['stage']:.2f} | "
            f"{pair(v, 'hop_length_d', 'salt_length_d')} | {sd['hop_length_d']:.1f} | "
            f"{pair(v, 'hop_height_d', 'salt_height_d', -0.5, '.2f')} | "
            f"{sd['hop_height_d']:.2f} | {pair(v, 'hop_velocity', 'salt_velocity', 0, '.2f')} | "
            f"{sd['velocity']:.2f} | {max(flvb):.2f}-{min(flvb):.2f} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--job", required=True, help="a main job's output folder")
    parser.add_argument("--out", default="doc/figures")
    parser.add_argument("--table", help="write the Markdown table here (default: print it)")
    args = parser.parse_args(argv)
    values = run_values(args.job)
    if not any(all(mode in v for mode in MODES) for v in values.values()):
        parser.error(f"no finished run in {args.job}")
    for path in figures(values, args.out):
        print(f"bench/flume_comparison.py: wrote {path}")
    text = table(values)
    if args.table:
        Path(args.table).write_text(text)
    else:
        print(text)


if __name__ == "__main__":
    main()
