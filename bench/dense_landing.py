#!/usr/bin/env python3
"""The dense landing of issue 25 side by side: 3240 grains on a simple cubic lattice fall
together in still water onto a flat bed and each other (bench/in.dense_landing, pair
bedload/restitution's walton law at 1e-3 s) against LAMMPS's pair granular at the
rigid-limit stiffness (bench/in.dense_landing_soft, 2.7e-5 s), one run after the other in
one invocation, frictionless and with mu = 0.4.

For each run: LAMMPS's loop time (wall clock, one rank) per simulated second, the mean
contacts and sweeps per step, solves that reached the sweep budget, the largest overlap, and
the final state: the settled bed's bulk solid fraction and height (bench/dense_state.py).
The hard-contact runs go through the sweep budgets of --iterations (pair keyword
iterations); the ratios are to the soft run of the same mu and seed.

Usage: PYTHONPATH=python /usr/bin/python3 bench/dense_landing.py [--mu 0 0.4]
       [--iterations 10 20 50] [--seeds 482748] [--steps 1500] [--dt 1e-3] [--sweeps colours]
       [--impact-depth all]
       [--out bench/results/dense_landing]
"""

import argparse
import json
import re
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

from bedload import runner  # noqa: E402
from dense_state import dump_bed_state  # noqa: E402  (bench/, the script's own folder)

HARD = REPO / "bench" / "in.dense_landing"
SOFT = REPO / "bench" / "in.dense_landing_soft"
SOFT_STEP = 2.7e-5     # s, bench/in.dense_landing_soft
HARD_STEP = 1e-3       # s, bench/in.dense_landing
DIAMETER = 0.5         # cm
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", re.M)
MEAN = re.compile(r"^MEAN contacts (\S+) vsweeps (\S+) psweeps (\S+) overlap (\S+)", re.M)
END = re.compile(r"^END unconverged (\S+) fallbacks (\S+) missed (\S+)", re.M)


def run(script, folder, variables):
    folder.mkdir(parents=True, exist_ok=True)
    log = folder / "log.lammps"
    variables = dict(variables, out=folder / "final.dump")
    start = time.perf_counter()
    runner.run("lmp_bedload", script, variables=variables, timeout=7200,
               extra_args=("-log", str(log), "-screen", "none"))
    wall = time.perf_counter() - start
    text = log.read_text()
    loop, _, steps = LOOP.findall(text)[-1]
    result = dict(variables, out=str(variables["out"]), loop_s=float(loop), steps=int(steps),
                  wall_s=wall)
    mean, end = MEAN.search(text), END.search(text)
    if mean:
        result.update(contacts=float(mean[1]), vsweeps=float(mean[2]),
                      psweeps=float(mean[3]), mean_overlap=float(mean[4]))
    if end:
        result.update(unconverged=float(end[1]), fallbacks=float(end[2]), missed=float(end[3]))
    result.update(dump_bed_state(folder / "final.dump", DIAMETER))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mu", type=float, nargs="+", default=[0.0, 0.4])
    parser.add_argument("--iterations", type=int, nargs="+", default=[10, 20, 50],
                        help="sweep budgets of the hard-contact runs (pair keyword)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[482748])
    parser.add_argument("--steps", type=int, default=1500, help="hard-contact steps")
    parser.add_argument("--dt", type=float, default=HARD_STEP, help="hard-contact step (s)")
    parser.add_argument("--sweeps", default="colours", choices=("colours", "jacobi"))
    parser.add_argument("--impact-depth", nargs="+", default=["all"],
                        help="pair keyword impact_depth (all, or N >= 0; needs colours)")
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "dense_landing"))
    parser.add_argument("--analyse", action="store_true",
                        help="no runs: the final states again from the dumps of --out's "
                             "dense_landing.json, and the tables")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.analyse:
        results = json.loads((out / "dense_landing.json").read_text())
        soft = {}
        for r in results:
            r.update(dump_bed_state(r["out"], DIAMETER))
            if "cost_ratio" not in r:
                soft[(r["mu"], r["seed"])] = r
            else:
                reference = soft[(r["mu"], r["seed"])]
                r.update(solid_fraction_change=r["solid_fraction"] / reference["solid_fraction"]
                         - 1.0, height_change=r["height"] / reference["height"] - 1.0)
        write_tables(out, results)
        return
    simulated = args.steps * args.dt
    results = []
    for mu in args.mu:
        for seed in args.seeds:
            soft = run(SOFT, out / f"soft_mu{mu:g}_{seed}",
                       {"mu": mu, "seed": seed, "steps": round(simulated / SOFT_STEP)})
            soft.update(label="pair granular", cpu_per_simulated_s=soft["loop_s"] / simulated)
            results.append(soft)
            print(f"mu {mu:g} seed {seed} soft: {soft['cpu_per_simulated_s']:.1f} s per "
                  f"simulated s, phi {soft['solid_fraction']:.4f}, height "
                  f"{soft['height'] / DIAMETER:.2f} d", flush=True)
            for depth, budget in ((d, b) for d in args.impact_depth for b in args.iterations):
                reach = "" if depth == "all" else f"_depth{depth}"
                hard = run(HARD, out / f"hard_mu{mu:g}_it{budget}{reach}_{seed}",
                           {"mu": mu, "seed": seed, "steps": args.steps, "dt": args.dt,
                            "iterations": budget, "sweeps": args.sweeps, "depth": depth})
                step = "" if args.dt == HARD_STEP else f", dt {args.dt:g} s"
                step += "" if depth == "all" else f", impact_depth {depth}"
                hard.update(label=f"walton, iterations {budget}{step}",
                            cpu_per_simulated_s=hard["loop_s"] / simulated,
                            cost_ratio=hard["loop_s"] / soft["loop_s"],
                            solid_fraction_change=hard["solid_fraction"] / soft["solid_fraction"]
                            - 1.0, height_change=hard["height"] / soft["height"] - 1.0)
                results.append(hard)
                print(f"mu {mu:g} seed {seed} iterations {budget}: cost {hard['cost_ratio']:.3f}"
                      f" x soft, phi {hard['solid_fraction_change']:+.2%}, height "
                      f"{hard['height_change']:+.2%}, sweeps {hard['vsweeps']:.1f} + "
                      f"{hard['psweeps']:.1f}", flush=True)
                (out / "dense_landing.json").write_text(json.dumps(results, indent=1))
    write_tables(out, results)


def write_tables(out, results):
    lines = ["| mu | seed | model | CPU s per simulated s | cost / soft | contacts per grain | "
             "sweeps (velocity + position) | solves at the budget | largest overlap | "
             "solid fraction | height (d) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        hard = "cost_ratio" in r
        lines.append(
            f"| {r['mu']:g} | {r['seed']} | {r['label']} | {r['cpu_per_simulated_s']:.2f} | "
            + (f"{r['cost_ratio']:.3f} | {r['contacts'] / 3240:.2f} | "
               f"{r['vsweeps']:.1f} + {r['psweeps']:.1f} | "
               f"{r['unconverged'] / r['steps']:.0%} | " if hard else "1 | | | | ")
            + f"{r['overlap']:.4f} | {r['solid_fraction']:.4f}"
            + (f" ({r['solid_fraction_change']:+.2%})" if hard else "")
            + f" | {r['height'] / DIAMETER:.3f}"
            + (f" ({r['height_change']:+.2%})" if hard else "") + " |")
    text = "\n".join(lines)
    (out / "dense_landing.md").write_text(text + "\n")
    (out / "dense_landing.json").write_text(json.dumps(results, indent=1))
    print(text)


if __name__ == "__main__":
    main()
