#!/usr/bin/env python3
"""Wall-clock cost of each BEDLOAD effect per particle-step on the states the main job
really simulates: its own stage-2 starts (OUT/runR/multi/init.data: the grains placed by
the single stage's p(y) and u_p(y), bedload.pipeline.write_multi_start), 5000 grains by
default, at the Eq. 7 step of the run, against LAMMPS's floor on the same grains.

Each case is one LAMMPS process: read the start, WARMUP steps with the case's own styles
(so the state is the one that case simulates), then STEPS steps timed by LAMMPS's "Loop
time". The cases add one effect at a time, from the floor (fix nve/sphere + fix gravity
+ fix enforce2d, a reflecting wall at the bottom so no grain is lost) through fix
bedload/drag (weight, drag, added mass, log law), fix bedload/wall and pair
bedload/restitution to the main job's statistics; LAMMPS's references run on the same
grains: the floor with its cheapest neighbor list (pair_style zero, half list, the main
job's cutoff and skin) and with its own granular pair (gran/hooke). Every case of every
scene runs once per round, the rounds one after the other (so model and floor alternate
through whatever else the shared machine does); each case's time is its best round.

Scenes: Table 1 runs 1, 3 and 5 (2d, the main job's regular bed) and "3d": run 3's start
spread over a periodic slab 4 d wide (the grains keep x, y and the velocity; z uniform,
so none overlaps; fix bedload/wall's bed is flat in 3d, doc/fix_bedload_wall.rst).

The starts come from --job OUT (a main job's output folder) or are made here: run R's
single stage with the main job's settings but --single-blocks blocks, then its stage-2
start with --grains grains (cached in --out/starts).

--instructions adds callgrind instruction counts per particle-step for run 3 (the
difference of a STEPS/10-step and a 0-step run after the warm-up; a second view: they do
not count the time of divisions, roots, exponentials and cache misses).

Usage: PYTHONPATH=python /usr/bin/python3 bench/wallclock.py [--rounds 5] [--scenes 1 3 5 3d]
       [--job OUT] [--grains 5000] [--warmup 400] [--steps 1000] [--instructions]
       [--out bench/results/wallclock]
"""

import argparse
import json
import re
import subprocess
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# bedload from python/: run as PYTHONPATH=python /usr/bin/python3 bench/wallclock.py

from bedload import datafile, model, pipeline, runner  # noqa: E402
from bedload.job import Settings  # noqa: E402
from bedload.layout import RunLayout, stage_dir  # noqa: E402
from bedload.progress import Progress  # noqa: E402

LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                  re.M)
# LAMMPS's timer sections of the timed run (avg time column)
SECTION = re.compile(r"^(Pair|Neigh|Comm|Modify|Output|Other)\s*\|\s*[0-9.eE+-]*\s*\|\s*"
                     r"([0-9.eE+-]+)", re.M)
SECTIONS = ("Pair", "Neigh", "Comm", "Modify", "Other")
SLAB_WIDTH = 4.0    # 3d scene: periodic width in z, grain diameters

SETUP = """units cgs
dimension {dim}
boundary p f p
atom_style sphere
atom_modify map array
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
read_data {init}
timestep {dt!r}
neighbor {skin!r} bin
neigh_modify binsize {bins!r}
thermo {thermo}
"""


def hooke_stiffness(case, steps_per_contact=20):
    """k_n of gran/hooke whose contact time pi sqrt(m / (2 k_n)) between two grains is
    `steps_per_contact` Eq. 7 steps: soft enough to be stable at that step, so that it
    measures what LAMMPS's granular pair costs per step on these grains (not a model of
    them: their contacts then last 20 steps)."""
    mass = case.s * case.rho * np.pi / 6 * case.d ** 3
    contact_time = steps_per_contact * case.dt_eq7
    return mass * np.pi ** 2 / (2 * contact_time ** 2)


def commands(case, dim, bed):
    """The LAMMPS commands of each effect for `case` (bedload.model.Case), as in.bedload
    writes them."""
    c = case
    fluid = f"fix fluid all bedload/drag fluid {c.rho!r} {c.nu!r} weight {c.g!r} 0 -1 0"
    drag = f"drag {c.cd_inf!r} {c.c_re!r}"
    log = f"flow log {c.ustar!r} {c.kappa!r} {c.ks!r} 0.0"
    nbins, vmax = 60, 16 * c.ustar
    lmax, hmax = (20 + 400 * c.taustar) * c.d, (4 + 20 * c.taustar) * c.d
    wall = f"fix bed all bedload/wall {bed} diameter {c.d!r} plane 0.0 restitution " \
           f"{c.e!r} {c.f!r}"
    return {
        "reflect_both": "fix lid all wall/reflect ylo EDGE yhi EDGE",
        "reflect_lid": "fix lid all wall/reflect yhi EDGE",
        "two_d": "fix 2d all enforce2d" if dim == 2 else "",
        "floor": f"fix nve all nve/sphere\nfix grav all gravity {c.g!r} vector 0 -1 0",
        "list": f"pair_style zero {c.d!r}\npair_coeff * *",
        "hooke": f"pair_style gran/hooke {hooke_stiffness(c)!r} NULL 0 NULL 0 0\npair_coeff * *",
        "weight": f"{fluid} drag off addedmass 0",
        "still": f"{fluid} {drag} addedmass 0",
        "added": f"{fluid} {drag} addedmass {c.cm!r}",
        "log": f"{fluid} {drag} addedmass {c.cm!r} {log}",
        "wall": wall,
        "pair": "pair_style bedload/restitution rounds 10 tolerance 0.01 iterations 1000 "
                f"solve yes rest auto\npair_coeff * * {c.e_p!r} {c.f_p!r}",
        "stats": f"{wall} histogram {nbins} {vmax!r} {lmax!r} {hmax!r} events ev.txt 1000\n"
                 f"fix coll all bedload/collisions histogram {nbins} 0.0 {hmax!r} "
                 f"events coll.txt 1000\n"
                 f"compute layers all chunk/atom bin/1d y 0.0 {0.1 * c.d!r} bound y 0.0 "
                 f"{c.h!r} units box discard yes\n"
                 f"fix prof all ave/chunk 10 100 1000 layers vx vy ave running file prof.txt",
    }


# (name, effects): the ladder, each case the effects of commands() it enables
CASES = (
    ("floor: nve/sphere + gravity (+ enforce2d)", ("floor", "two_d", "reflect_both")),
    ("floor + LAMMPS neighbor list (pair zero)", ("floor", "two_d", "reflect_both", "list")),
    ("floor + LAMMPS gran/hooke", ("floor", "two_d", "reflect_both", "hooke")),
    ("bedload/drag: weight only (drag off)", ("weight", "two_d", "reflect_both")),
    ("  + drag (still fluid)", ("still", "two_d", "reflect_both")),
    ("  + added mass", ("added", "two_d", "reflect_both")),
    ("  + log-law flow", ("log", "two_d", "reflect_both")),
    ("  + bed (fix bedload/wall)", ("log", "two_d", "reflect_lid", "wall")),
    ("  + collisions (pair bedload/restitution): full model", ("log", "two_d", "reflect_lid",
                                                               "wall", "pair")),
    ("  + the main job's statistics", ("log", "two_d", "reflect_lid", "stats", "pair")),
)
FLOOR, DRAG_LOG, FULL = CASES[0][0], CASES[6][0], CASES[8][0]


def script(case, start, dim, bed, effects, warmup, steps):
    cmds = commands(case, dim, bed)
    # in.bedload's neighbor settings for every case, LAMMPS's references too: the skin
    # (d at the Eq. 7 step: 1.5 U(h) dt < d in Table 1) and bins of the whole cutoff
    skin = case.d
    body = "\n".join(cmds[e] for e in effects if cmds[e])
    text = SETUP.format(dim=dim, init=start, dt=case.dt_eq7, skin=skin, bins=case.d + skin,
                        thermo=max(steps, 1))
    return text + body + f"\nrun {warmup}\nrun {steps}\n"


GLASS = 6.3e11    # Young's modulus of glass (dyn/cm^2), as bench/granular_cost.py


def glass_scripts(case, start, warmup, steps):
    """Per simulated second on run 3's start: the full model at the Eq. 7 step, and the
    same drag and bed with LAMMPS's pair granular (hertz/material, tsuji damping at the
    same restitution, frictionless) at glass stiffness for the grain-grain contacts, at
    1/20 of the Hertz contact time (bench/granular_cost.py). (name, script, dt) each."""
    import granular_cost    # bench/, on sys.path as this script's folder
    dt_glass = granular_cost.FRACTION * granular_cost.hertz_contact_time(GLASS, case)
    glass_pair = (f"pair_style granular\npair_coeff * * hertz/material {GLASS!r} {case.e_p!r} "
                  f"{granular_cost.POISSON!r} tangential linear_nohistory 0.0 0.0 "
                  f"damping tsuji")
    full = script(case, start, 2, case.bed, CASES[8][1], warmup, steps)
    cmds = commands(case, 2, case.bed)
    body = "\n".join(cmds[e] for e in ("log", "two_d", "reflect_lid", "wall")) + "\n" + glass_pair
    glass = SETUP.format(dim=2, init=start, dt=dt_glass, skin=case.d, bins=2 * case.d,
                         thermo=steps) + body + f"\nrun {warmup}\nrun {steps}\n"
    return [("full model, Eq. 7 step", full, case.dt_eq7),
            ("drag + bed + pair granular at glass stiffness", glass, dt_glass)]


def make_start(run, out, grains, single_grains, single_blocks):
    """Run `run`'s stage-2 start in `out` (its single stage with the main job's settings,
    `single_grains` grains, at most `single_blocks` blocks); returns its path (an existing
    one is kept)."""
    case = model.case(run)
    settings = replace(Settings(), runs=(run,), grains=grains, single_grains=single_grains,
                       blocks=single_blocks)
    init = RunLayout(stage_dir(out, case, "multi")).init
    if init.exists():
        return init
    with Progress(sys.stderr, 30.0) as progress:
        progress.expected = 1
        summary = pipeline.single_stage(case, settings, out, progress)
    return pipeline.write_multi_start(case, settings, out, summary)


def slab_start(start, path, case, seed=3):
    """The 2d start `start` spread over a periodic slab SLAB_WIDTH d wide in z."""
    text = Path(start).read_text()
    box = [tuple(float(v) for v in re.search(rf"^(\S+) (\S+) {a}lo {a}hi", text, re.M).groups())
           for a in "xyz"]
    atoms = text.split("Atoms # sphere")[1].split("Velocities")[0]
    rows = np.array([line.split() for line in atoms.strip().splitlines()], dtype=float)
    vel = np.array([line.split() for line in text.split("Velocities")[1].strip().splitlines()],
                   dtype=float)
    rng = np.random.default_rng(seed)
    width = SLAB_WIDTH * case.d
    z = rng.random(len(rows)) * width
    positions = np.column_stack([rows[:, 4], rows[:, 5], z])
    box[2] = (0.0, width)
    datafile.write_spheres(path, "BEDLOAD bench/wallclock.py: a 2d stage-2 start in a 3d slab",
                           box, positions, case.d, rows[0, 3], velocities=vel[:, 1:4],
                           ids=rows[:, 0].astype(int))
    return path


def loop_time(lmp, text, folder):
    path = Path(folder) / "in.case"
    path.write_text(text)
    proc = subprocess.run([str(lmp), "-in", str(path), "-log", "log.lammps", "-screen", "none",
                           "-nocite"], cwd=folder, capture_output=True, text=True,
                          env=runner.mpi_environment())
    log = (Path(folder) / "log.lammps").read_text()
    if proc.returncode != 0:
        raise RuntimeError(f"LAMMPS failed on\n{text}\n{log[-2000:]}{proc.stderr[-1000:]}")
    loop = LOOP.findall(log)[-1]
    timed = log[log.rindex("Loop time of"):]
    sections = {}
    for name, seconds in SECTION.findall(timed):
        sections.setdefault(name, float(seconds))
    return float(loop[0]), int(loop[2]), int(loop[3]), sections


def instructions(lmp, text0, text1, folder):
    counts = []
    for text in (text0, text1):
        path = Path(folder) / "in.case"
        path.write_text(text)
        out = Path(folder) / "callgrind.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(lmp),
                        "-in", str(path), "-log", "none", "-screen", "none", "-nocite"],
                       check=True, capture_output=True, cwd=folder)
        counts.append(int(re.search(r"^summary:\s+(\d+)", out.read_text(), re.M).group(1)))
    return counts[1] - counts[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--scenes", nargs="+", default=["1", "3", "5", "3d"])
    parser.add_argument("--cases", type=int, nargs="+", help="case numbers (1-based)")
    parser.add_argument("--job", type=Path, help="a main job's output folder (its starts)")
    parser.add_argument("--grains", type=int, default=5000)
    parser.add_argument("--single-blocks", type=int, default=4)
    parser.add_argument("--single-grains", type=int, default=Settings.single_grains)
    parser.add_argument("--warmup", type=int, default=400)
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--instructions", action="store_true")
    parser.add_argument("--glass", action="store_true",
                        help="also the cost per simulated second against pair granular at "
                             "glass stiffness on run 3's start")
    parser.add_argument("--glass-steps", type=int, default=2000)
    parser.add_argument("--lmp", type=Path, default=None,
                        help="the LAMMPS executable (default: bedload's lmp_bedload)")
    parser.add_argument("--out", type=Path, default=REPO / "bench" / "results" / "wallclock")
    args = parser.parse_args()
    args.lmp = args.lmp or Path(runner.lmp_bedload_path())
    args.out.mkdir(parents=True, exist_ok=True)
    starts_dir = (args.job or args.out / "starts").resolve()

    scenes = {}
    for name in args.scenes:
        run = 3 if name == "3d" else int(name)
        case = model.case(run)
        if args.job:    # a main job's own start, never one made in its folder
            start = RunLayout(stage_dir(starts_dir, case, "multi")).init
            if not start.exists():
                parser.error(f"--job {args.job}: no stage-2 start {start} (run {run})")
        else:
            start = make_start(run, starts_dir, args.grains, args.single_grains,
                               args.single_blocks)
        if name == "3d":
            start = slab_start(start, args.out / "run3_slab.data", case)
            scenes[name] = (case, start, 3, "flat")
        else:
            bed = f"random {case.bed_seed}" if case.bed == "random" else case.bed
            scenes[name] = (case, start, 2, bed)
    cases = [c for k, c in enumerate(CASES, 1) if not args.cases or k in args.cases]

    times = {s: {c[0]: [] for c in cases} for s in scenes}
    parts = {s: {} for s in scenes}    # LAMMPS's timer sections of each case's best round
    counts = {}
    glass = {}    # cost per simulated second (s/s), each round
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(args.rounds):
            for s, (case, start, dim, bed) in scenes.items():
                for name, effects in cases:
                    text = script(case, start.resolve(), dim, bed, effects, args.warmup,
                                  args.steps)
                    seconds, steps, atoms, sections = loop_time(args.lmp, text, tmp)
                    times[s][name].append(seconds)
                    if seconds <= min(times[s][name]):
                        parts[s][name] = sections
                    counts[s] = atoms
            if args.glass and "3" in scenes:
                case, start, _, _ = scenes["3"]
                for name, text, dt in glass_scripts(case, start.resolve(), args.warmup // 10,
                                                    args.glass_steps):
                    seconds, steps, _, _ = loop_time(args.lmp, text, tmp)
                    glass.setdefault(name, []).append(seconds / (steps * dt))
            print(f"round {rnd + 1} of {args.rounds} done", file=sys.stderr, flush=True)
        calls = {}
        if args.instructions and "3" in scenes:
            case, start, dim, bed = scenes["3"]
            few = max(1, args.steps // 10)
            for name, effects in cases:
                pair = [script(case, start.resolve(), dim, bed, effects, args.warmup, n)
                        for n in (0, few)]
                calls[name] = instructions(args.lmp, *pair, tmp) / (few * counts["3"])

    results = {"grains": counts, "steps": args.steps, "warmup": args.warmup,
               "rounds": args.rounds, "scenes": {}}
    lines = [f"# bench/wallclock.py: {args.rounds} rounds, {args.warmup} warm-up + {args.steps} "
             f"timed steps, best round per case", ""]
    for s in scenes:
        best = {name: min(t) for name, t in times[s].items()}
        floor = best.get(FLOOR)
        results["scenes"][s] = {"best_s": best, "all_s": times[s], "sections_s": parts[s]}
        title = "3d slab (run 3's start)" if s == "3d" else f"run {s}"
        lines += [f"## {title}: {counts[s]} grains, dt = {scenes[s][0].dt_eq7:.4g} s", "",
                  "| case | best loop time (s) | ns per particle-step | x floor | spread |",
                  "|---|---|---|---|---|"]
        for name, t in best.items():
            ratio = f"{t / floor:.2f}" if floor else "-"
            spread = max(times[s][name]) / t
            per = 1e9 * t / (args.steps * counts[s])
            lines.append(f"| {name.strip()} | {t:.3f} | {per:.1f} | {ratio} | {spread:.2f} |")
        lines += ["", "LAMMPS's timer sections of each best round, ns per particle-step (Modify: "
                  "the fixes; Pair: the pair style; Neigh: building the neighbor list):", "",
                  "| case | " + " | ".join(SECTIONS) + " |", "|---|" + "---|" * len(SECTIONS)]
        for name in best:
            row = [1e9 * parts[s][name].get(k, 0.0) / (args.steps * counts[s]) for k in SECTIONS]
            lines.append(f"| {name.strip()} | " + " | ".join(f"{v:.1f}" for v in row) + " |")
        lines.append("")
    if calls:
        floor = calls.get(FLOOR)
        lines += ["## run 3: callgrind instructions per particle-step", "",
                  "| case | instructions | x floor |", "|---|---|---|"]
        for name, n in calls.items():
            lines.append(f"| {name.strip()} | {n:.0f} | {n / floor:.2f} |" if floor else
                         f"| {name.strip()} | {n:.0f} | - |")
        results["instructions"] = calls
    if glass:
        best = {name: min(t) for name, t in glass.items()}
        names = list(best)
        lines += ["## run 3: wall-clock seconds per simulated second", "",
                  "| model | s per simulated s | x full model |", "|---|---|---|"]
        for name in names:
            lines.append(f"| {name} | {best[name]:.4g} | {best[name] / best[names[0]]:.0f} |")
        lines.append("")
        results["per_simulated_second"] = {"best": best, "all": glass}
    text = "\n".join(lines) + "\n"
    print(text)
    (args.out / "wallclock.md").write_text(text)
    (args.out / "wallclock.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
