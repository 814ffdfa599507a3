#!/usr/bin/env python3
"""The 10-layer bed of issue 25 side by side: a bed of 4693 grains over a rough bottom of
frozen grains, settled, then at rest in water and under a prescribed log-law flow, with
pair bedload/restitution's walton law at 1e-3 s (bench/in.bed10_settle, bench/in.bed10)
and with LAMMPS's pair granular at the rigid-limit stiffness (bench/in.bed10_settle_soft,
bench/in.bed10_soft, 2.7e-5 s), one run after the other in one invocation, one rank each.

Each model settles its own bed from the same lattice over the same bottom, and goes on
from it: started from the hard-contact bed, whose overlaps reach the 1% tolerance, a soft
bed springs apart and compacts (by about 2% in solid fraction, its surface a quarter of a
diameter lower), which is not the soft model's own bed. Each flow's log law has its zero
level (datum) at the same place relative to its bed's own surface: half a diameter below
it, the surface the level where the solid fraction falls to half its bulk value.

For each run: LAMMPS's loop time (wall clock) per simulated second and its ratio to the
soft run's, the mean sweeps per step, the bed (bulk solid fraction, surface) at the end,
and the statistics: the transport rate per unit width
q_s = (pi d^3 / 6) sum(u_x) / (L_x L_z) averaged over the second half of the run,
with its standard error from 10 blocks, and the kinetic energy at the end.

Usage: PYTHONPATH=python /usr/bin/python3 bench/bed10.py [--ustar 9.0] [--iterations 10 20]
       [--beta0 0.0] [--impact-depth all] [--rest-time 1] [--flow-time 2]
       [--bottom-seed 11] [--out bench/results/bed10]
"""

import argparse
import json
import math
import re
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]

from bedload import runner  # noqa: E402
from dense_state import dump_bed_state  # noqa: E402  (bench/, the script's own folder)

SETTLE = REPO / "bench" / "in.bed10_settle"
SETTLE_SOFT = REPO / "bench" / "in.bed10_settle_soft"
HARD = REPO / "bench" / "in.bed10"
SOFT = REPO / "bench" / "in.bed10_soft"
HARD_STEP, SOFT_STEP = 1e-3, 2.7e-5    # s
DIAMETER = 0.5                          # cm
CELL_AREA = 10.0 * 10.0                 # cm^2, L_x L_z
GRAIN_VOLUME = math.pi * DIAMETER ** 3 / 6
BLOCKS = 10
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", re.M)
END = re.compile(r"^END unconverged (\S+) missed (\S+)", re.M)


def thermo_rows(text):
    """The last run's thermo table: (names, rows)."""
    names, rows = None, []
    for line in text.splitlines():
        words = line.split()
        if words[:2] == ["Step", "Time"]:
            names, rows = words, []
            continue
        if names and len(words) == len(names):
            try:
                rows.append([float(w) for w in words])
            except ValueError:
                continue
    return names, np.array(rows)


def run(script, folder, variables, simulated):
    folder.mkdir(parents=True, exist_ok=True)
    log = folder / "log.lammps"
    runner.run("lmp_bedload", script, variables=variables, timeout=7200,
               extra_args=("-log", str(log), "-screen", "none"))
    text = log.read_text()
    loop = float(LOOP.findall(text)[-1][0])
    names, rows = thermo_rows(text)
    time = rows[:, names.index("Time")]
    flux = GRAIN_VOLUME * rows[:, names.index("c_flux")] / CELL_AREA
    late = time > time[-1] - 0.5 * simulated
    blocks = np.array_split(flux[late], BLOCKS)
    means = np.array([b.mean() for b in blocks])
    result = {"variables": {k: str(v) for k, v in variables.items()}, "loop_s": loop,
              "cpu_per_simulated_s": loop / simulated, "transport_rate": float(means.mean()),
              "transport_rate_error": float(means.std(ddof=1) / math.sqrt(BLOCKS)),
              "kinetic_energy_end": float(rows[-1, names.index("c_ke")])}
    if "c_p[7]" in names:
        # means over the thermo rows (every step), the first row (the setup) left out
        for key, column in (("contacts", "c_p[6]"), ("vsweeps", "c_p[7]"),
                            ("psweeps", "c_p[8]"), ("residual", "c_p[14]")):
            result[key] = float(rows[1:, names.index(column)].mean())
    end = END.search(text)
    if end:
        result.update(unconverged=float(end[1]), missed=float(end[2]))
    return result


def bed_of(dump):
    """The bed at the end of a run: bulk solid fraction, surface height (cm) and the datum
    of a log law half a diameter below the surface."""
    state = dump_bed_state(dump, DIAMETER, floor=DIAMETER, grain_type=1)
    # bed_state's height is above the floor (the bottom grains' top, y = d)
    surface = state["height"] + DIAMETER
    return dict(state, surface=surface, datum=surface - 0.5 * DIAMETER)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ustar", type=float, default=9.0,
                        help="shear velocity of the flow (cm/s; 9 is a Shields number of 0.1)")
    parser.add_argument("--iterations", type=int, nargs="+", default=[10, 20])
    parser.add_argument("--beta0", type=float, nargs="+", default=[0.0],
                        help="the walton law's tangential recoil for the flow runs (the soft "
                             "contact's undamped tangential spring recoils like about 0.44)")
    parser.add_argument("--impact-depth", nargs="+", default=["all"],
                        help="pair keyword impact_depth of the flow runs (all, or N >= 0)")
    parser.add_argument("--rest-time", type=float, default=1.0)
    parser.add_argument("--flow-time", type=float, default=2.0)
    parser.add_argument("--settle-steps", type=int, default=3000)
    parser.add_argument("--bottom-seed", type=int, default=11,
                        help="seed of the rough bottom's random heights (both models)")
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "bed10"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    restart = out / "bed10.restart"
    soft_restart = out / "bed10_soft.restart"
    beds = {}
    for script, saved, dump, steps, label in (
            (SETTLE, restart, out / "settled.dump", args.settle_steps, "walton"),
            (SETTLE_SOFT, soft_restart, out / "settled_soft.dump",
             round(args.settle_steps * HARD_STEP / SOFT_STEP), "pair granular")):
        runner.run("lmp_bedload", script, timeout=7200,
                   variables={"steps": steps, "restart": saved, "dump": dump,
                              "bottom_seed": args.bottom_seed},
                   extra_args=("-log", str(dump.with_suffix(".log")), "-screen", "none"))
        beds[label] = bed_of(dump)
        bed = beds[label]
        print(f"settled ({label}): solid fraction {bed['solid_fraction']:.4f}, surface at "
              f"{bed['surface'] / DIAMETER:.2f} d, datum {bed['datum']:.3f} cm", flush=True)
    settled, soft_bed = beds["walton"], beds["pair granular"]
    results = {"settled": settled, "settled_soft": soft_bed, "runs": []}

    def record(result, phase, label, folder):
        result.update(phase=phase, label=label, bed=bed_of(folder / "end.dump"))
        results["runs"].append(result)
        (out / "bed10.json").write_text(json.dumps(results, indent=1))
        return result

    def compared(hard, soft):
        gap = hard["transport_rate"] - soft["transport_rate"]
        error = math.hypot(hard["transport_rate_error"], soft["transport_rate_error"])
        hard.update(cost_ratio=hard["loop_s"] / soft["loop_s"],
                    transport_gap_in_errors=gap / error if error > 0 else 0.0)

    # at rest: each model from its own settled bed
    rest_common = {"ustar": 0.0, "datum": settled["datum"], "ks": DIAMETER,
                   "restart": restart}
    folder = out / "rest_soft"
    soft = run(SOFT, folder, dict(rest_common, restart=soft_restart, datum=soft_bed["datum"],
                                  steps=round(args.rest_time / SOFT_STEP),
                                  out=folder / "end.dump"), args.rest_time)
    soft = record(soft, "rest", "pair granular", folder)
    for budget in [1000] + args.iterations:
        folder = out / f"rest_it{budget}"
        hard = run(HARD, folder, dict(rest_common, steps=round(args.rest_time / HARD_STEP),
                                      iterations=budget, out=folder / "end.dump"),
                   args.rest_time)
        compared(hard, soft)
        record(hard, "rest", f"walton, iterations {budget}", folder)

    # under flow: each model from its own settled bed, the datum under its own surface
    folder = out / "flow_soft"
    soft = run(SOFT, folder, {"ustar": args.ustar, "datum": soft_bed["datum"], "ks": DIAMETER,
                              "restart": soft_restart, "steps": round(args.flow_time / SOFT_STEP),
                              "out": folder / "end.dump"}, args.flow_time)
    soft = record(soft, "flow", "pair granular", folder)
    for beta0 in args.beta0:
        for depth in args.impact_depth:
            for budget in args.iterations:
                tag = (f"flow_it{budget}" + (f"_beta{beta0:g}" if beta0 != 0.0 else "")
                       + (f"_depth{depth}" if depth != "all" else ""))
                folder = out / tag
                hard = run(HARD, folder,
                           {"ustar": args.ustar, "datum": settled["datum"], "ks": DIAMETER,
                            "restart": restart, "steps": round(args.flow_time / HARD_STEP),
                            "iterations": budget, "beta0": beta0, "depth": depth,
                            "out": folder / "end.dump"},
                           args.flow_time)
                compared(hard, soft)
                label = (f"walton, iterations {budget}" + (f", beta0 {beta0:g}" if beta0 else "")
                         + (f", impact_depth {depth}" if depth != "all" else ""))
                record(hard, "flow", label, folder)

    lines = ["| phase | model | CPU s per simulated s | cost / soft | sweeps (velocity + "
             "position) | solves at the budget | q_s (cm^2/s) | hard - soft (standard errors) "
             "| kinetic energy at the end (erg) | solid fraction at the end | surface at the "
             "end (d) | datum (cm) |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results["runs"]:
        hard = "cost_ratio" in r
        steps = float(r["variables"]["steps"])
        lines.append(
            f"| {r['phase']} | {r['label']} | {r['cpu_per_simulated_s']:.2f} | "
            + (f"{r['cost_ratio']:.3f} | {r['vsweeps']:.1f} + {r['psweeps']:.1f} | "
               f"{r['unconverged'] / steps:.0%} | " if hard else "1 | | | ")
            + f"{r['transport_rate']:.4g} +- {r['transport_rate_error']:.2g} | "
            + (f"{r['transport_gap_in_errors']:+.1f} | " if hard else " | ")
            + f"{r['kinetic_energy_end']:.3g} | {r['bed']['solid_fraction']:.4f} | "
            + f"{r['bed']['surface'] / DIAMETER:.2f} | {float(r['variables']['datum']):.3f} |")
    text = "\n".join(lines)
    (out / "bed10.md").write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
