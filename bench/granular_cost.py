#!/usr/bin/env python3
"""The hard-sphere styles against LAMMPS's soft-sphere pair granular in the same scene
(bench/in.frozen_bed: grains saltating over frozen bed grains in the flow of Table 1
run 3): CPU time per simulated second and the distance of p(y) and of the mean grain
velocity from the hard-sphere small-step limit (pair bedload/restitution at 1/8 of the
Eq. 7 step).

pair granular: hertz/material with tsuji damping at the same normal restitution
(0.8 grain-grain, 0.4 grain-bed), frictionless, Poisson ratio 0.3, at Young's moduli
6.3e11 dyn/cm^2 (glass), 1e9 and 1e8 (softened, as users do), with the time step 1/20 of
the Hertz contact time at an impact speed of 100 cm/s. Times are LAMMPS's loop times of
the statistics run on one rank, measured one after another in one invocation.

Usage: PYTHONPATH=python /usr/bin/python3 bench/granular_cost.py [--time 5] [--glass-time 0.2]
       [--out bench/results/granular]
"""

import argparse
import json
import math
import re
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# bedload from python/: run as PYTHONPATH=python /usr/bin/python3 bench/granular_cost.py
# from the clone's top folder, or after pip install -e . (README, The main job)

from bedload import model, runner, stats  # noqa: E402
from bedload import readers  # noqa: E402

SCENE = REPO / "bench" / "in.frozen_bed"
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", re.M)
POISSON = 0.3
IMPACT_SPEED = 100.0      # cm/s, the fast end of grain-grain relative speeds
FRACTION = 1.0 / 20       # time step / contact time


def hertz_contact_time(young, case):
    """2.87 (m*^2 / (R* E*^2 v))^(1/5) for a grain on a frozen bed grain (m* = the grain's
    inertial mass with added mass, R* = d/4, E* = E / (2 (1 - nu^2)))."""
    volume = math.pi / 6 * case.d ** 3
    inertia = case.s * case.rho * volume + 0.5 * case.rho * volume
    e_star = young / (2 * (1 - POISSON ** 2))
    return 2.87 * (inertia ** 2 / (case.d / 4 * e_star ** 2 * IMPACT_SPEED)) ** 0.2


def run_scene(folder, model_name, dt, time, young=1e9):
    folder.mkdir(parents=True, exist_ok=True)
    runner.run("lmp_bedload", SCENE, timeout=7200,
               variables={"model": model_name, "dt": dt, "time": time, "young": young,
                          "out": folder, "bl_potentials": REPO / "potentials"},
               extra_args=("-log", str(folder / "log.lammps"), "-screen", "none"))
    loop = float(LOOP.findall((folder / "log.lammps").read_text())[-1][0])
    block = readers.read_chunk_blocks(folder / "profile.txt")[-1]
    width = stats.bin_widths(block.coord)
    pdf = block.count / (block.count.sum() * width)
    u_mean = readers.read_summary(folder / "summary.txt")["u_mean"]
    return {"model": model_name, "dt": dt, "young": young, "time": time,
            "cpu_per_simulated_s": loop / time, "pdf": pdf.tolist(),
            "width": width.tolist(), "u_mean": u_mean}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--time", type=float, default=5.0, help="simulated s of statistics")
    parser.add_argument("--glass-time", type=float, default=0.2,
                        help="simulated s for glass stiffness (cost only)")
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "granular"))
    args = parser.parse_args()
    out = Path(args.out)
    case = model.case(3)
    eq7 = case.dt_eq7
    results = []
    for factor in (0.125, 1.0, 4.0):
        r = run_scene(out / f"restitution_{factor:g}", "restitution", factor * eq7, args.time)
        r["label"] = f"bedload/restitution, dt = {factor:g} x Eq. 7"
        results.append(r)
        print(r["label"], f"{r['cpu_per_simulated_s']:.3f} CPU s per simulated s", flush=True)
    for young, time in ((1e8, args.time), (1e9, args.time), (6.3e11, args.glass_time)):
        tc = hertz_contact_time(young, case)
        r = run_scene(out / f"granular_{young:g}", "granular", FRACTION * tc, time, young)
        r["label"] = f"granular E = {young:g} dyn/cm^2, dt = t_c/20 = {FRACTION * tc:.2e} s"
        r["contact_time"] = tc
        results.append(r)
        print(r["label"], f"{r['cpu_per_simulated_s']:.3f} CPU s per simulated s", flush=True)
    reference = results[0]
    width = np.array(reference["width"])
    eq7_cost = results[1]["cpu_per_simulated_s"]
    lines = ["| model | time step (s) | p(y) L1 from reference | mean u (cm/s) | "
             "CPU s per simulated s | cost / restitution at Eq. 7 |", "|---|---|---|---|---|---|"]
    for r in results:
        r["pdf_l1"] = stats.l1_distance(r["pdf"], reference["pdf"], width)
        r["cost_ratio"] = r["cpu_per_simulated_s"] / eq7_cost
        note = "" if r["time"] == args.time else f" ({r['time']:g} s only: cost)"
        lines.append(f"| {r['label']}{note} | {r['dt']:.3e} | {r['pdf_l1']:.4f} | "
                     f"{r['u_mean']:.2f} | {r['cpu_per_simulated_s']:.3f} | "
                     f"{r['cost_ratio']:.1f} |")
    text = "\n".join(lines)
    (out / "granular.md").write_text(text + "\n")
    (out / "granular.json").write_text(json.dumps(results, indent=1))
    print(text)


if __name__ == "__main__":
    main()
