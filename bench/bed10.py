#!/usr/bin/env python3
"""The 10-layer bed of issue 25 side by side: a bed of 4693 grains over a rough bottom of
frozen grains, settled once (bench/in.bed10_settle), then at rest in water and under a
prescribed log-law flow with pair bedload/restitution's walton law at 1e-3 s
(bench/in.bed10) and with LAMMPS's pair granular at the rigid-limit stiffness
(bench/in.bed10_soft, 2.7e-5 s), one run after the other in one invocation, one rank each.

For each run: LAMMPS's loop time (wall clock) per simulated second and its ratio to the
soft run's, the mean sweeps per step, and the statistics: the transport rate per unit width
q_s = (pi d^3 / 6) sum(u_x) / (L_x L_z) averaged over the second half of the run,
with its standard error from 10 blocks, and the kinetic energy at the end.

Usage: PYTHONPATH=python /usr/bin/python3 bench/bed10.py [--ustar 9.0] [--iterations 10 20]
       [--rest-time 1] [--flow-time 2] [--out bench/results/bed10]
"""

import argparse
import json
import math
import re
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]

from bedload import runner  # noqa: E402
from bedload.readers import DumpFile  # noqa: E402
from dense_state import bed_state  # noqa: E402  (bench/, the script's own folder)

SETTLE = REPO / "bench" / "in.bed10_settle"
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ustar", type=float, default=9.0,
                        help="shear velocity of the flow (cm/s; 9 is a Shields number of 0.1)")
    parser.add_argument("--iterations", type=int, nargs="+", default=[10, 20])
    parser.add_argument("--rest-time", type=float, default=1.0)
    parser.add_argument("--flow-time", type=float, default=2.0)
    parser.add_argument("--settle-steps", type=int, default=3000)
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "bed10"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    restart = out / "bed10.restart"
    runner.run("lmp_bedload", SETTLE, timeout=7200,
               variables={"steps": args.settle_steps, "restart": restart,
                          "dump": out / "settled.dump"},
               extra_args=("-log", str(out / "settle.log"), "-screen", "none"))
    settled = DumpFile(out / "settled.dump")[-1]
    grains = settled["type"] == 1
    x, y, z = (settled[c][grains] for c in ("x", "y", "z"))
    box = tuple(tuple(row) for row in settled.box)
    state = bed_state(x, y, z, DIAMETER, box, floor=DIAMETER)
    # the log law's zero level half a diameter below the surface (phi at half the bulk)
    datum = state["height"] + DIAMETER - 0.5 * DIAMETER
    print(f"settled: solid fraction {state['solid_fraction']:.4f}, surface at "
          f"{(state['height'] + DIAMETER) / DIAMETER:.2f} d, datum {datum:.3f} cm", flush=True)
    results = {"settled": dict(state, datum=datum), "runs": []}
    for phase, ustar, simulated in (("rest", 0.0, args.rest_time),
                                    ("flow", args.ustar, args.flow_time)):
        common = {"ustar": ustar, "datum": datum, "ks": DIAMETER, "restart": restart}
        soft = run(SOFT, out / f"{phase}_soft",
                   dict(common, steps=round(simulated / SOFT_STEP)), simulated)
        soft.update(phase=phase, label="pair granular")
        results["runs"].append(soft)
        budgets = ([1000] if phase == "rest" else []) + args.iterations
        for budget in budgets:
            hard = run(HARD, out / f"{phase}_it{budget}",
                       dict(common, steps=round(simulated / HARD_STEP), iterations=budget),
                       simulated)
            gap = hard["transport_rate"] - soft["transport_rate"]
            error = math.hypot(hard["transport_rate_error"], soft["transport_rate_error"])
            hard.update(phase=phase, label=f"walton, iterations {budget}",
                        cost_ratio=hard["loop_s"] / soft["loop_s"],
                        transport_gap_in_errors=gap / error if error > 0 else 0.0)
            results["runs"].append(hard)
        (out / "bed10.json").write_text(json.dumps(results, indent=1))
    lines = ["| phase | model | CPU s per simulated s | cost / soft | sweeps (velocity + "
             "position) | solves at the budget | q_s (cm^2/s) | hard - soft (standard errors) "
             "| kinetic energy at the end (erg) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in results["runs"]:
        hard = "cost_ratio" in r
        steps = float(r["variables"]["steps"])
        lines.append(
            f"| {r['phase']} | {r['label']} | {r['cpu_per_simulated_s']:.2f} | "
            + (f"{r['cost_ratio']:.3f} | {r['vsweeps']:.1f} + {r['psweeps']:.1f} | "
               f"{r['unconverged'] / steps:.0%} | " if hard else "1 | | | ")
            + f"{r['transport_rate']:.4g} +- {r['transport_rate_error']:.2g} | "
            + (f"{r['transport_gap_in_errors']:+.1f} | " if hard else " | ")
            + f"{r['kinetic_energy_end']:.3g} |")
    text = "\n".join(lines)
    (out / "bed10.md").write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
