#!/usr/bin/env python3
"""Cost of the walton law (friction and rotation) against the restitution law, per
particle-step, on the main job's own state: run 3's stage-2 start (bench/wallclock.py's
start, 5000 grains by default), the full model (log-law drag, the regular bed, the pair)
at the Eq. 7 step, against LAMMPS's floor on the same grains.

Cases, each one LAMMPS process (WARMUP steps, then STEPS steps timed by "Loop time"),
alternating round by round; each case's time is its best round:
  floor                        fix nve/sphere + gravity + enforce2d (bench/wallclock.py)
  restitution law              the full model as in.bedload runs it
  restitution law, --before    the same with another build (--before LMP: today's baseline)
  walton law                   pair_coeff walton f_p mu beta0(e_p), the bed contact walton f mu
                               beta0(e): the seed's coefficients mapped (beta0 = (B/A)(1 - e) - 1
                               with the added mass), mu given (--mu)
The walton case also reports its sweeps per step, contacts per grain and ns per sweep
(compute pair outputs 6 and 7, every step).

Usage: PYTHONPATH=python /usr/bin/python3 bench/friction_cost.py [--rounds 3] [--grains 5000]
       [--warmup 200] [--steps 500] [--mu 0.4] [--before OTHER/lmp_bedload]
       [--out bench/results/friction]
"""

import argparse
import re
import tempfile
from pathlib import Path

import wallclock    # bench/, on sys.path as this script's folder
from bedload import model, runner
from bedload.job import Settings

REPO = Path(__file__).resolve().parents[1]


def beta0_for(e, added_mass_ratio):
    """The seed's tangential coefficient e as Walton's beta0 for a sticking impact without
    spin (doc/pair_bedload_restitution.rst): (B/A)(1 - e) - 1 with B/A = 1 + M r^2 / I,
    M = m (1 + added), on the bed and between equal grains alike; within [-1, 1]."""
    ratio = 1.0 + 2.5 * (1.0 + added_mass_ratio)
    return max(-1.0, min(1.0, ratio * (1.0 - e) - 1.0))


def walton_script(text, case, mu):
    added = case.cm / case.sigma_rel    # C_M rho V / m
    b_pair = beta0_for(case.e_p, added)
    b_bed = beta0_for(case.e, added)
    text = re.sub(r"pair_coeff \* \* \S+ \S+",
                  f"pair_coeff * * walton {case.f_p!r} {mu!r} {b_pair!r}",
                  text)
    text = re.sub(r"restitution \S+ \S+\n",
                  f"contact walton {case.f!r} {mu!r} {b_bed!r}\n", text)
    return text.replace("\nrun ", "\ncompute pp all pair bedload/restitution\n"
                                   "variable sw equal c_pp[7]\nvariable nc equal c_pp[6]\n"
                                   "fix sums all ave/time 1 1 1 v_sw v_nc ave running\n"
                                   "thermo_style custom step f_sums[1] f_sums[2]\nrun ", 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--grains", type=int, default=5000)
    parser.add_argument("--single-blocks", type=int, default=4)
    parser.add_argument("--warmup", type=int, default=200)
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--mu", type=float, default=0.4)
    parser.add_argument("--before", type=Path, help="another lmp_bedload: today's baseline")
    parser.add_argument("--start", type=Path,
                        help="run 3's stage-2 start (a main job's OUT/run3/multi/init.data); "
                             "default: made as bench/wallclock.py makes it")
    parser.add_argument("--out", type=Path, default=REPO / "bench" / "results" / "friction")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    case = model.case(3)
    start = args.start or wallclock.make_start(
        3, REPO / "bench" / "results" / "wallclock" / "starts", args.grains,
        Settings.single_grains, args.single_blocks)
    lmp = runner.lmp_bedload_path()
    full = wallclock.script(case, start, 2, case.bed, wallclock.CASES[8][1], args.warmup,
                            args.steps)
    floor = wallclock.script(case, start, 2, case.bed, wallclock.CASES[0][1], args.warmup,
                             args.steps)
    cases = [("floor: nve/sphere + gravity + enforce2d", lmp, floor),
             ("full model, restitution law", lmp, full)]
    if args.before:
        cases.append(("full model, restitution law, before", args.before, full))
    cases.append((f"full model, walton law (mu = {args.mu})", lmp,
                  walton_script(full, case, args.mu)))
    best = {}
    extra = {}
    for _ in range(args.rounds):
        for name, exe, text in cases:
            with tempfile.TemporaryDirectory() as folder:
                seconds, _, atoms, _ = wallclock.loop_time(exe, text, folder)
                log = (Path(folder) / "log.lammps").read_text()
            best[name] = min(best.get(name, float("inf")), seconds)
            rows = re.findall(r"^\s*\d+\s+(\S+)\s+(\S+)\s*$", log, re.M)
            if "walton" in name and rows:
                extra[name] = (float(rows[-1][0]), float(rows[-1][1]) / atoms, atoms)
    floor_time = best[cases[0][0]]
    lines = [f"# bench/friction_cost.py: run 3's stage-2 start, {args.grains} grains, "
             f"dt = {case.dt_eq7:.3g} s, {args.rounds} rounds, {args.warmup} + {args.steps} "
             "steps, best round per case", "",
             "| case | best loop time (s) | ns per particle-step | x floor |", "|---|---|---|---|"]
    for name, _, _ in cases:
        t = best[name]
        lines.append(f"| {name} | {t:.3f} | {1e9 * t / (args.grains * args.steps):.1f} | "
                     f"{t / floor_time:.2f} |")
    for name, (sweeps, contacts, atoms) in extra.items():
        lines += ["", f"{name}: {sweeps:.1f} sweeps per step, {contacts:.3f} contacts per "
                  "grain (means over the timed steps)"]
    text = "\n".join(lines) + "\n"
    (args.out / "friction_cost.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
