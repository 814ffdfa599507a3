#!/usr/bin/env python3
"""Cost per particle-step of the full model (bench/scene.py: drag, added mass, log law,
regular bed, grain collisions) from 10^3 to 10^6 grains in 2d, memory per grain, and MPI
strong scaling on 1 and 2 ranks at 10^5 grains.

Every size runs the same number of steps from the same start (the same stretch of the
same flow, at the same density), so the sizes differ only in N. Wall-clock loop times of LAMMPS (the machine is shared: every number is a ratio to a
baseline measured in the same invocation, and each case is run `--repeat` times, the
fastest kept). Memory: LAMMPS's 'Per MPI rank memory allocation' (it includes the
BEDLOAD styles' per-atom arrays, through their memory_usage()).

Usage: PYTHONPATH=python /usr/bin/python3 bench/scaling.py [--sizes 1e3 1e4 1e5 1e6] [--repeat 2]
       [--out bench/results/scaling]
"""

import argparse
import json
import re
import subprocess
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# bedload from python/: run as PYTHONPATH=python /usr/bin/python3 bench/scaling.py
# from the clone's top folder, or after pip install -e .; scene.py: bench/ is the script's folder
import scene  # noqa: E402
from bedload import runner  # noqa: E402

LMP = REPO / "build" / "lmp_bedload"
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
MEMORY = re.compile(r"Per MPI rank memory allocation \(min/avg/max\) = ([0-9.]+) \| "
                    r"([0-9.]+) \| ([0-9.]+) Mbytes")


def measure(grains, steps, ranks=1, body=scene.FULL):
    with tempfile.TemporaryDirectory() as tmp:
        text, count = scene.script(grains, body, steps)
        path = Path(tmp) / "in.scale"
        path.write_text(text)
        args = [str(LMP), "-in", str(path), "-log", "none", "-nocite"]
        if ranks > 1:
            args = ["mpirun", "-np", str(ranks), "--oversubscribe"] + args
        proc = subprocess.run(args, capture_output=True, text=True, cwd=tmp, check=True,
                              env=runner.mpi_environment())
        loop = LOOP.findall(proc.stdout)[-1]
        memory = MEMORY.findall(proc.stdout)[-1]
        return {"grains": count, "steps": steps, "ranks": ranks, "seconds": float(loop[0]),
                "per_particle_step_us": 1e6 * float(loop[0]) / (steps * count),
                "memory_mb_per_rank": float(memory[2])}


def best(grains, steps, ranks, repeat, body=scene.FULL):
    runs = [measure(grains, steps, ranks, body) for _ in range(repeat)]
    return min(runs, key=lambda r: r["seconds"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=float, nargs="+", default=[1e3, 1e4, 1e5, 1e6])
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--steps", type=int, default=200,
                        help="steps of every size (the same stretch of the same flow)")
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "scaling"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for size in args.sizes:
        grains = int(size)
        steps = args.steps
        r = best(grains, steps, 1, args.repeat)
        floor = best(grains, steps, 1, args.repeat, body=scene.FLOOR)
        r["floor_per_particle_step_us"] = floor["per_particle_step_us"]
        r["floor_memory_mb"] = floor["memory_mb_per_rank"]
        rows.append(r)
        print(f"{r['grains']:8d} grains, {steps} steps: {r['per_particle_step_us']:.3f} us per "
              f"particle-step (floor {floor['per_particle_step_us']:.3f}, ratio "
              f"{r['per_particle_step_us'] / floor['per_particle_step_us']:.2f}), "
              f"{r['memory_mb_per_rank']:.1f} MB", flush=True)
    base = next((r for r in rows if r["grains"] >= 1e5 * 0.99), rows[-1])
    for r in rows:
        r["relative_to_1e5"] = r["per_particle_step_us"] / base["per_particle_step_us"]
    big = [r for r in rows if r["grains"] >= 1e4]
    per_grain = None
    if len(big) >= 2:
        per_grain = ((big[-1]["memory_mb_per_rank"] - big[0]["memory_mb_per_rank"]) * 2 ** 20 /
                     (big[-1]["grains"] - big[0]["grains"]))
        print(f"memory per grain (full model, from {big[0]['grains']} to {big[-1]['grains']} "
              f"grains): {per_grain:.0f} bytes", flush=True)
    # strong scaling at 10^5 grains: 1 and 2 ranks, alternated
    grains = 100000
    steps = args.steps
    one, two = [], []
    for _ in range(args.repeat):
        one.append(measure(grains, steps, 1))
        two.append(measure(grains, steps, 2))
    t1 = min(r["seconds"] for r in one)
    t2 = min(r["seconds"] for r in two)
    print(f"strong scaling, {one[0]['grains']} grains, {steps} steps: 1 rank {t1:.2f} s, 2 ranks "
          f"{t2:.2f} s, speed-up {t1 / t2:.2f}", flush=True)
    result = {"sizes": rows, "memory_bytes_per_grain": per_grain,
              "strong_scaling": {"grains": one[0]["grains"], "steps": steps, "one_rank_s": t1,
                                 "two_ranks_s": t2, "speedup": t1 / t2}}
    (out / "scaling.json").write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
