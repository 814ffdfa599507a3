#!/usr/bin/env python3
"""What accuracy costs in time (issue 6): the statistics of Table 1 runs against the time
step, from 1/8 to 8 times the Eq. 7 step, and the CPU time per simulated second.

For each run (default 1, 3, 5): one single stage gives p(y) and the mean grain velocity,
the control volume holds N grains (MPM rate, --grains target), and the same start (one
data file) is run in multi mode at every step factor, with statistics over the same
simulated time. Errors are against the smallest step (the small-step limit): L1 distance
of p(y) (bins of d/2), the p(y)-weighted relative change of u_p(y), and the relative
differences of the bed-contact rate, the collision rate and the mean hop length and
height. At 4x the Eq. 7 step the collision-handling options of pair bedload/restitution
are swept too: rounds 10 and 100 (the sweep uses 1000), overlap tolerance 0.001 and 0.05
(default 0.01). The sampling error of the reference is the same distance between two smallest-step
runs started from different placements (different seeds). CPU time is LAMMPS's loop time
of the statistics run (one rank; the machine is shared, so read ratios, measured one
after another in one invocation).

Usage: PYTHONPATH=python /usr/bin/python3 bench/accuracy_cost.py [--runs 1 3 5] [--grains 1000] [--time 10]
       [--out bench/results/accuracy] [--jobs 2]
Writes accuracy.json, accuracy.md (table) and accuracy.png (error against cost).
"""

import argparse
import json
import re
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# bedload from python/: run as PYTHONPATH=python /usr/bin/python3 bench/accuracy_cost.py
# from the clone's top folder, or after pip install -e . (README, The main job)

from bedload import model, paths, physics, pipeline, runner, stats  # noqa: E402
from bedload.job import QUICK  # noqa: E402
from bedload.layout import stage_dir  # noqa: E402
from bedload.placement import place_grains, write_data  # noqa: E402
from bedload.progress import Progress  # noqa: E402
from bedload import readers  # noqa: E402

FACTORS = (0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", re.M)


def loop_seconds(log):
    """CPU seconds of the last run command (the statistics run) in a LAMMPS log."""
    times = LOOP.findall(Path(log).read_text())
    return float(times[-1][0])


OPTIONS = ({"rounds": 10}, {"rounds": 100}, {"pair_tolerance": 0.001}, {"pair_tolerance": 0.05})
OPTION_FACTOR = 4.0    # the collision-handling options are swept at this step


def run_multi(case, init, folder, factor, args, seed=0, options=None):
    folder.mkdir(parents=True, exist_ok=True)
    variables = {"bl_run": case.run, "mode": "multi", "init": init, "dt_factor": factor,
                 "block": args.time / 10, "blocks": 10, "spinup": 1.0, "tolerance": 1e-12,
                 "out": folder, "dump_time": args.time, "trace_time": 0.0, "traced": 2,
                 "rounds": 1000, "seed": 20241 + seed}
    variables.update(options or {})
    runner.run("lmp_bedload", paths.main_script(), variables=variables, timeout=3600,
               extra_args=("-log", str(folder / "log.lammps"), "-screen", "none"))
    summary = readers.read_summary(folder / "summary.txt")
    profile = stats.coarsen(stats.online_profile(folder / "profile.txt"), 5)
    return {"factor": factor, "options": options or {}, "dt": summary["dt"], "cpu_s": loop_seconds(folder / "log.lammps"),
            "simulated_s": summary["stats_time"], "summary": summary,
            "centres": profile.centres.tolist(), "pdf": profile.pdf.tolist(),
            "u": profile.u.tolist()}


def errors(result, reference):
    width = stats.bin_widths(np.array(reference["centres"]))
    pdf, ref_pdf = np.array(result["pdf"]), np.array(reference["pdf"])
    u, ref_u = np.array(result["u"]), np.array(reference["u"])
    w = ref_pdf * width
    s, r = result["summary"], reference["summary"]

    def rel(key, per_grain_time=False):
        a, b = s[key], r[key]
        if per_grain_time:
            a, b = a / (s["grains"] * s["stats_time"]), b / (r["grains"] * r["stats_time"])
        return abs(a - b) / abs(b) if b else float("nan")

    return {"pdf_l1": stats.l1_distance(pdf, ref_pdf, width),
            "u_profile": physics.weighted_profile_change(ref_u, u, w),
            "contact_rate": rel("contacts", True), "collision_rate": rel("collisions", True),
            "hop_length": rel("hop_length"), "hop_height": rel("hop_height")}


def multi_starts(run, target_grains, base, seeds=(0, 1)):
    """The main job's stage-2 starts of a run: a single stage (500 grains, 5 s) gives p(y)
    and the mean grain velocity, the MPM control volume holds about target_grains, placed
    by p(y) once per seed. Returns (case, grains, [init data files])."""
    case = model.case(run)
    settings = replace(QUICK, runs=(run,), single_grains=500, block=1.0, blocks=5,
                       spinup=1.0, tolerance=1e-12, dump_time=5.0, trace_time=0.0,
                       traced=2)
    import io
    with Progress(io.StringIO()) as progress:
        single = pipeline.single_stage(case, settings, base, progress)
    grains, length = model.control_volume(case, single["u_mean"], target_grains)
    profile = stats.online_profile(stage_dir(base, run, "single") / "profile.txt")
    inits = []
    for seed in seeds:
        placed = place_grains(profile, case, grains, length, 1000 * run + seed)
        init = base / f"init{seed}.data"
        write_data(init, case, placed, length, f"accuracy sweep run {run} seed {seed}")
        inits.append(init)
    return case, grains, inits


def sweep_run(run, args, out):
    base = out / f"run{run}"
    case, grains, inits = multi_starts(run, args.grains, base)
    results = [run_multi(case, inits[0], base / f"dt{f:g}", f, args) for f in FACTORS]
    twin = run_multi(case, inits[1], base / f"dt{FACTORS[0]:g}_seed1", FACTORS[0], args, seed=1)
    options = [run_multi(case, inits[0], base / ("opt_" + "_".join(f"{k}{v:g}" for k, v in o.items())),
                         OPTION_FACTOR, args, options=o) for o in OPTIONS]
    reference = results[0]
    for r in results:
        r["errors"] = errors(r, reference)
    noise = errors(twin, reference)
    eq7 = next(r for r in results if r["factor"] == 1.0)

    def add_cost(r):
        r["cpu_per_simulated_s"] = r["cpu_s"] / r["simulated_s"]
        r["cost_ratio_to_eq7"] = r["cpu_per_simulated_s"] / (eq7["cpu_s"] / eq7["simulated_s"])

    for r in results:
        add_cost(r)
        print(f"run {run} dt {r['factor']:5g} x Eq.7: p(y) L1 {r['errors']['pdf_l1']:.4f}, "
              f"u_p {r['errors']['u_profile']:.4f}, contacts {r['errors']['contact_rate']:.4f}, "
              f"collisions {r['errors']['collision_rate']:.4f}, CPU/sim s "
              f"{r['cpu_per_simulated_s']:.3f} ({r['cost_ratio_to_eq7']:.3f} x Eq.7)", flush=True)
    for r in options:
        r["errors"] = errors(r, reference)
        add_cost(r)
        print(f"run {run} dt {OPTION_FACTOR:g} x Eq.7 with {r['options']}: p(y) L1 "
              f"{r['errors']['pdf_l1']:.4f}, collisions {r['errors']['collision_rate']:.4f}, "
              f"cost {r['cost_ratio_to_eq7']:.3f} x Eq.7 (rounds saturated in "
              f"{r['summary']['rounds_saturated']:.4f} of steps)", flush=True)
    print(f"run {run} sampling (two seeds at the smallest step): " +
          ", ".join(f"{k} {v:.4f}" for k, v in noise.items()), flush=True)
    length = float(results[0]["summary"]["length"])    # the control volume's (cm)
    return {"run": run, "grains": grains, "length_d": length / case.d, "results": results,
            "options": options, "noise": noise}


def table(sweeps):
    lines = ["| run | N | dt / Eq. 7 | p(y) L1 | u_p(y) | contact rate | collision rate | "
             "hop length | hop height | CPU s per simulated s | cost / Eq. 7 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for sw in sweeps:
        for r in sw["results"]:
            e = r["errors"]
            lines.append(f"| {sw['run']} | {sw['grains']} | {r['factor']:g} | {e['pdf_l1']:.4f} | "
                         f"{e['u_profile']:.4f} | {e['contact_rate']:.4f} | "
                         f"{e['collision_rate']:.4f} | {e['hop_length']:.4f} | "
                         f"{e['hop_height']:.4f} | {r['cpu_per_simulated_s']:.3f} | "
                         f"{r['cost_ratio_to_eq7']:.3f} |")
        for r in sw["options"]:
            e = r["errors"]
            label = ", ".join(f"{k} {v:g}" for k, v in r["options"].items())
            lines.append(f"| {sw['run']} | {sw['grains']} | {r['factor']:g}, {label} | "
                         f"{e['pdf_l1']:.4f} | {e['u_profile']:.4f} | {e['contact_rate']:.4f} | "
                         f"{e['collision_rate']:.4f} | {e['hop_length']:.4f} | "
                         f"{e['hop_height']:.4f} | {r['cpu_per_simulated_s']:.3f} | "
                         f"{r['cost_ratio_to_eq7']:.3f} |")
        n = sw["noise"]
        lines.append(f"| {sw['run']} | sampling | (two seeds) | {n['pdf_l1']:.4f} | "
                     f"{n['u_profile']:.4f} | {n['contact_rate']:.4f} | "
                     f"{n['collision_rate']:.4f} | {n['hop_length']:.4f} | "
                     f"{n['hop_height']:.4f} | | |")
    return "\n".join(lines)


def figure(sweeps, path):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(10, 3.6), layout="constrained")
    axes = fig.subplots(1, 3)
    for ax, (key, label) in zip(axes, (("pdf_l1", "p(y): L1 distance"),
                                       ("u_profile", "u_p(y): relative change"),
                                       ("collision_rate", "collision rate: relative"))):
        for sw in sweeps:
            cost = [r["cpu_per_simulated_s"] for r in sw["results"][1:]]
            err = [max(r["errors"][key], 1e-5) for r in sw["results"][1:]]
            line, = ax.loglog(cost, err, marker="o", label=f"run {sw['run']}")
            for r, c, e in zip(sw["results"][1:], cost, err):
                ax.annotate(f"{r['factor']:g}", (c, e), fontsize=6)
            ax.axhline(max(sw["noise"][key], 1e-5), color=line.get_color(), ls=":", lw=0.8)
        ax.axhline(0.03, color="k", lw=0.8, ls="--")
        ax.set_xlabel("CPU s per simulated s (1 core)")
        ax.set_title(label, fontsize=9)
    axes[0].set_ylabel("error against dt = Eq. 7 / 8")
    axes[0].legend(fontsize=7)
    fig.savefig(path, dpi=100)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, nargs="+", default=[1, 3, 5])
    parser.add_argument("--grains", type=int, default=1000)
    parser.add_argument("--time", type=float, default=10.0, help="simulated s of statistics")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "accuracy"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with ThreadPoolExecutor(args.jobs) as pool:
        sweeps = list(pool.map(lambda run: sweep_run(run, args, out), args.runs))
    (out / "accuracy.json").write_text(json.dumps(sweeps, indent=1, default=float))
    (out / "accuracy.md").write_text(table(sweeps) + "\n")
    figure(sweeps, out / "accuracy.png")
    print(table(sweeps))


if __name__ == "__main__":
    main()
