#!/usr/bin/env python3
"""What the contact solve of pair bedload/restitution (issue 11) changes and costs, against
the rounds-only scheme it replaces (`solve no rest 0 rounds 100`, the defaults before it).

A. Accuracy, runs 1, 3 and 5 of Table 1 in multi mode (1000 grains, 10 s of statistics
   after a 1 s spin-up, the main job's stage-2 starts): the new defaults and the old scheme
   at the Eq. 7 step and at 8x, against the new defaults at 1/8 of the Eq. 7 step (the
   small-step limit); the sampling error is the distance between two starts (seeds) at the
   Eq. 7 step.
B. Run 5 multi with 2000 grains at 8x the Eq. 7 step for 20 s, default settings: steps
   over the tolerance, the worst overlap in 200 dumped frames, energy redos, NaN, lost grains.
C. Wall-clock cost on the main job's stage-2 start of run 3 (5000 grains): new and old
   scheme alternated, five times each, best of five, loop time of the statistics run
   (1 s after a 1 s spin-up) per particle-step.
I. Instruction counts of C's start (callgrind, 0.3 s): whole program and pair compute.
D. A dense case: examples/contacts/in.landing3d (360 grains landing in 3d, 0.5 s), new and
   old scheme: loop time, overlaps at the end, steps over the tolerance.

Usage: PYTHONPATH=python:tests/python /usr/bin/python3 bench/contact_solve.py [--parts A B C D I] [--out bench/results/contacts]
Writes contacts.json and prints one line per measurement (bench/results/contacts.log).
"""

import argparse
import json
import re
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import SimpleNamespace

REPO = Path(__file__).resolve().parents[1]
# bedload: run as PYTHONPATH=python /usr/bin/python3 bench/contact_solve.py from the clone's
# top folder (or after pip install -e .); accuracy_cost.py: bench/ is the script's folder

import accuracy_cost as ac  # noqa: E402
from bedload import invariants, paths, runner  # noqa: E402

NEW = {"rounds": 10}    # run_multi's own default is rounds 1000
OLD = {"rounds": 100, "solve": "no", "rest": 0}
KEYS = ("pdf_l1", "u_profile", "contact_rate", "collision_rate", "hop_length", "hop_height")


def fmt(e):
    return ", ".join(f"{k} {e[k]:.4f}" for k in KEYS)


def accuracy(run, out):
    base = out / f"run{run}"
    case, grains, inits = ac.multi_starts(run, 1000, base)
    args = SimpleNamespace(time=10.0)
    ref = ac.run_multi(case, inits[0], base / "new_dt0.125", 0.125, args, options=NEW)
    cases = {}
    for label, factor, options, init in (("new 1", 1.0, NEW, 0), ("old 1", 1.0, OLD, 0),
                                         ("new 1 seed1", 1.0, NEW, 1), ("new 8", 8.0, NEW, 0),
                                         ("old 8", 8.0, OLD, 0)):
        folder = base / label.replace(" ", "_")
        cases[label] = ac.run_multi(case, inits[init], folder, factor, args, options=options,
                                    seed=init)
    result = {"run": run, "grains": grains, "reference_collision_rate":
              ref["summary"]["collision_rate"], "rows": {}}
    for label, r in cases.items():
        e = ac.errors(r, ref)
        s = r["summary"]
        result["rows"][label] = {"errors": e, "collision_rate": s["collision_rate"],
                                 "tolerance_missed": s.get("tolerance_missed", 0.0),
                                 "rounds_saturated": s["rounds_saturated"],
                                 "solve_contacts_mean": s.get("solve_contacts_mean", 0.0),
                                 "cpu_s": r["cpu_s"], "simulated_s": r["simulated_s"]}
        print(f"A run {run} {label} x Eq.7 against new at 1/8: {fmt(e)}; collision rate "
              f"{s['collision_rate']:.3f} (ref {ref['summary']['collision_rate']:.3f}); steps "
              f"over tolerance {s.get('tolerance_missed', 0):.0f}", flush=True)
    sampling = ac.errors(cases["new 1 seed1"], cases["new 1"])
    new_vs_old = ac.errors(cases["new 1"], cases["old 1"])
    result["sampling"], result["new_vs_old_eq7"] = sampling, new_vs_old
    print(f"A run {run} sampling (two starts, Eq. 7): {fmt(sampling)}", flush=True)
    print(f"A run {run} new against old at Eq. 7: {fmt(new_vs_old)}", flush=True)
    return result


def hard(out):
    base = out / "run5_8x_2000"
    case, grains, inits = ac.multi_starts(5, 2000, base, seeds=(0,))
    r = ac.run_multi(case, inits[0], base / "new_dt8", 8.0, SimpleNamespace(time=20.0),
                     options={**NEW, "dump_time": 0.1})
    found = invariants.invariants(base / "new_dt8", grains, case.d)
    s = found["summary"]
    result = {"grains": grains, "frames": found["frames"], "overlap_max": found["overlap_max"],
              "tolerance_missed": s["tolerance_missed"], "energy_fallbacks":
              s["energy_fallbacks"], "finite": found["summary_finite"] and found["dump_finite"],
              "counts": found["counts"], "bed_gap_min": found["bed_gap_min"],
              "collision_energy_gain_max": found.get("collision_energy_gain_max"),
              "solve_contacts_mean": s["solve_contacts_mean"], "cpu_s": r["cpu_s"],
              "simulated_s": r["simulated_s"]}
    print(f"B run 5, {grains} grains, 8x Eq. 7, {r['simulated_s']:.1f} s: steps over tolerance "
          f"{s['tolerance_missed']:.0f}, worst overlap in {found['frames']} frames "
          f"{found['overlap_max']:.4f} d, energy redos {s['energy_fallbacks']:.0f}, finite "
          f"{result['finite']}, grain counts {found['counts']}, bed gap min "
          f"{found['bed_gap_min']:.2e} d", flush=True)
    return result


def cost(out, repeats=5):
    base = out / "run3_cost"
    case, grains, inits = ac.multi_starts(3, 5000, base, seeds=(0,))
    args = SimpleNamespace(time=1.0)
    times = {"new": [], "old": []}
    pair_times = {"new": [], "old": []}    # the pair's own section of the loop time
    steps = None
    for k in range(repeats):
        for label, options in (("new", NEW), ("old", OLD)):
            folder = base / f"{label}{k}"
            r = ac.run_multi(case, inits[0], folder, 1.0, args, options=options)
            steps = r["summary"]["steps"]
            times[label].append(r["cpu_s"] / (steps * grains))
            pair_times[label].append(pair_seconds(folder / "log.lammps") / (steps * grains))
    best = {k: min(v) for k, v in times.items()}
    best_pair = {k: min(v) for k, v in pair_times.items()}
    result = {"grains": grains, "steps": steps, "per_particle_step_s": times, "best": best,
              "ratio_new_to_old": best["new"] / best["old"],
              "pair_per_particle_step_s": pair_times, "best_pair": best_pair,
              "pair_ratio_new_to_old": best_pair["new"] / best_pair["old"]}
    print(f"C run 3 stage-2 start, {grains} grains, {steps:.0f} steps: best of {repeats} "
          f"{best['new'] * 1e6:.3f} us (new) and {best['old'] * 1e6:.3f} us (old) per "
          f"particle-step: new/old = {result['ratio_new_to_old']:.3f}; all: " +
          ", ".join(f"{k} " + " ".join(f"{t * 1e6:.3f}" for t in v) for k, v in times.items()),
          flush=True)
    print(f"C the pair alone: best of {repeats} {best_pair['new'] * 1e6:.4f} us (new) and "
          f"{best_pair['old'] * 1e6:.4f} us (old) per particle-step: new/old = "
          f"{result['pair_ratio_new_to_old']:.3f}; all: " +
          ", ".join(f"{k} " + " ".join(f"{t * 1e6:.4f}" for t in v)
                    for k, v in pair_times.items()), flush=True)
    return result


def instructions(out):
    """Instruction counts (valgrind --tool=callgrind, repeatable on a shared machine) of the
    same start, 0.3 s (420 steps): the whole program and the pair's compute, inclusive."""
    import subprocess
    base = out / "run3_cost"
    case, grains, inits = ac.multi_starts(3, 5000, base, seeds=(0,))
    counts = {}
    for label, options in (("new", NEW), ("old", OLD)):
        folder = base / f"callgrind_{label}"
        folder.mkdir(parents=True, exist_ok=True)
        variables = {"bl_run": 3, "mode": "multi", "init": inits[0], "dt_factor": 1.0,
                     "block": 0.1, "blocks": 1, "spinup": 0.2, "tolerance": 1e-12,
                     "out": folder, "dump_time": 10.0, "trace_time": 0.0, "traced": 2,
                     "seed": 20241, **options}
        profile = folder / "callgrind.out"
        command = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={profile}"] + \
            runner.command("lmp_bedload", paths.main_script(), variables=variables,
                           extra_args=("-log", str(folder / "log.lammps"), "-screen", "none"))
        subprocess.run(command, cwd=paths.main_script().parent, env=runner.mpi_environment(),
                       check=True, capture_output=True, timeout=3600)
        text = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(profile)],
                              capture_output=True, text=True, check=True).stdout
        total = re.search(r"^\s*([\d,]+) \(100.0%\)\s+PROGRAM TOTALS", text, re.M).group(1)
        pair = re.search(r"^\s*([\d,]+) \([\d.]+%\)\s+\S*PairBedloadRestitution::compute",
                         text, re.M).group(1)
        counts[label] = {"total": int(total.replace(",", "")), "pair": int(pair.replace(",", ""))}
    result = {"counts": counts,
              "total_new_to_old": counts["new"]["total"] / counts["old"]["total"],
              "pair_new_to_old": counts["new"]["pair"] / counts["old"]["pair"]}
    print(f"I run 3 stage-2 start, {grains} grains, 420 steps, instructions: whole program "
          f"new/old = {result['total_new_to_old']:.4f} ({counts['new']['total']:.4g} and "
          f"{counts['old']['total']:.4g}), pair compute new/old = "
          f"{result['pair_new_to_old']:.4f} ({counts['new']['pair']:.4g} and "
          f"{counts['old']['pair']:.4g})", flush=True)
    return result


PAIR_SECTION = re.compile(r"^Pair\s*\|\s*([0-9.eE+-]+)", re.M)


def pair_seconds(log):
    """Seconds in the Pair section of the last run's timing breakdown (min over ranks)."""
    return float(PAIR_SECTION.findall(Path(log).read_text())[-1])


LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms")


def dense(out):
    result = {}
    for label, variables in (("new", {}), ("old", {"rounds": 100, "solve": "no", "rest": 0})):
        folder = out / f"landing_{label}"
        folder.mkdir(parents=True, exist_ok=True)
        settings = {"bl_potentials": REPO / "potentials", "out": folder, "t_end": 0.5, "nx": 6,
                    "nz": 6, "layers": 9, **variables}
        text = runner.run("lmp_bedload", REPO / "examples" / "contacts" / "in.landing3d",
                          variables=settings, timeout=3600,
                          extra_args=("-log", str(folder / "log.lammps"))).stdout
        seconds, steps, atoms = LOOP.findall(text)[-1]
        from bedload.readers import read_frames
        import numpy as np
        from scipy.spatial import cKDTree
        f = read_frames(folder / "landing3d.dump")[-1]
        box = f.box[:, 1] - f.box[:, 0]
        x = np.column_stack([f["x"] - f.box[0, 0], f["y"], f["z"] - f.box[2, 0]])
        x[:, 0] %= box[0]
        x[:, 2] %= box[2]
        tree = cKDTree(x, boxsize=[box[0], 1e9, box[2]])
        pairs = tree.query_pairs(0.5 * 0.99, output_type="ndarray")
        worst = 0.0
        if len(pairs):
            d = x[pairs[:, 0]] - x[pairs[:, 1]]
            d[:, 0] -= np.round(d[:, 0] / box[0]) * box[0]
            d[:, 2] -= np.round(d[:, 2] / box[2]) * box[2]
            worst = float(np.max(1 - np.linalg.norm(d, axis=1) / 0.5))
        result[label] = {"loop_s": float(seconds), "steps": int(steps), "atoms": int(atoms),
                         "pairs_over_tolerance": int(len(pairs)), "worst_overlap": worst,
                         "per_particle_step_s": float(seconds) / (int(steps) * int(atoms))}
        print(f"D landing3d 360 grains 0.5 s, {label}: loop {float(seconds):.2f} s "
              f"({result[label]['per_particle_step_s'] * 1e6:.2f} us per particle-step), pairs "
              f"overlapping by more than 1% of d at the end {len(pairs)}, worst {worst:.3f} d",
              flush=True)
    result["ratio_new_to_old"] = result["new"]["loop_s"] / result["old"]["loop_s"]
    print(f"D new/old loop time {result['ratio_new_to_old']:.3f}", flush=True)
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--parts", nargs="+", default=["A", "B", "C", "D", "I"])
    parser.add_argument("--runs", type=int, nargs="+", default=[1, 3, 5])
    parser.add_argument("--out", default=str(REPO / "bench" / "results" / "contacts"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    if "C" in args.parts:    # timing first, alone on the machine
        results["cost"] = cost(out)
    if "I" in args.parts:
        results["instructions"] = instructions(out)
    if "D" in args.parts:
        results["dense"] = dense(out)
    if "A" in args.parts:
        with ThreadPoolExecutor(2) as pool:
            results["accuracy"] = list(pool.map(lambda run: accuracy(run, out), args.runs))
    if "B" in args.parts:
        results["hard"] = hard(out)
    (out / "contacts.json").write_text(json.dumps(results, indent=1, default=float))


if __name__ == "__main__":
    main()
