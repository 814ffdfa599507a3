#!/usr/bin/env python3
"""Instructions per particle-step of each BEDLOAD effect against LAMMPS's floor (fix
nve/sphere plus fix gravity) on the same grains (bench/scene.py: grains saltating over
the regular bed), counted with valgrind --tool=callgrind (repeatable on a shared machine,
unlike wall-clock time). Each case runs 0 and STEPS steps; the difference divided by
STEPS * GRAINS is the cost per particle-step. The cases add one effect at a time.

After the ladder, two tables put the full model next to what LAMMPS itself costs on the
same grains: its cheapest neighbor list (pair_style zero: a half list, newton on, the
same cutoff and skin) and its own granular pair style (gran/hooke), and the neighbor
skin swept from 0.5 to 2 d for pair zero and the full model.

Usage: PYTHONPATH=python /usr/bin/python3 bench/effect_cost.py [grains] [steps] [--only floor,full]
"""

import argparse
import re
import subprocess
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# scene.py: bench/ is the script's folder, first on sys.path; it needs bedload: run as
# PYTHONPATH=python /usr/bin/python3 bench/effect_cost.py from the clone's top folder
import scene  # noqa: E402

LMP = REPO / "build" / "lmp_bedload"

F = scene.FLUID
CASES = {
    "floor: nve/sphere + gravity": scene.FLOOR,
    "bedload/drag: weight only (drag off)": f"{F} drag off addedmass 0",
    "  + drag (still fluid)": f"{F} addedmass 0",
    "  + added mass": f"{F} addedmass 0.5",
    "  + log-law flow": f"{F} addedmass 0.5{scene.LOG}",
    "  + bed (fix bedload/wall, regular)": f"{F} addedmass 0.5{scene.LOG}\n{scene.WALL}",
    "  + bed event file": f"{F} addedmass 0.5{scene.LOG}\n{scene.WALL} events ev.txt 100",
    "  + grain collisions (pair bedload/restitution)":
        f"{F} addedmass 0.5{scene.LOG}\n{scene.WALL} events ev.txt 100\n{scene.PAIR}",
    "  + collision statistics (fix bedload/collisions)":
        f"{F} addedmass 0.5{scene.LOG}\n{scene.WALL} events ev.txt 100\n{scene.PAIR}\n"
        "fix coll all bedload/collisions histogram 50 0 5",
    "  + p(y), u_p(y) histograms (chunk/atom + ave/chunk every 10 steps)":
        f"{F} addedmass 0.5{scene.LOG}\n{scene.WALL} events ev.txt 100\n{scene.PAIR}\n"
        "fix coll all bedload/collisions histogram 50 0 5\n"
        "compute layers all chunk/atom bin/1d y 0.0 0.05 units box\n"
        "fix prof all ave/chunk 10 4 40 layers vx vy ave running",
    "full model without outputs (drag, added mass, log law, bed, collisions)": scene.FULL,
}

# LAMMPS's own pair styles on the floor scene: the neighbor list alone (pair zero does
# nothing with it) and the granular pair users compare with (no bed, no drag)
PAIR_ZERO = "pair_style zero 0.5\npair_coeff * *"
REFERENCES = {
    "floor + LAMMPS neighbor list (pair zero: half list, newton on)":
        f"{scene.FLOOR}\n{PAIR_ZERO}",
    "floor + LAMMPS granular pair (gran/hooke, no bed, no drag)":
        f"{scene.FLOOR}\npair_style gran/hooke 2e5 NULL 50 NULL 0 0\npair_coeff * *",
}
SKINS = (0.25, 0.5, 0.75, 1.0)    # cm: 0.5 to 2 d


def instructions(body, steps, grains):
    with tempfile.TemporaryDirectory() as tmp:
        text, count = scene.script(grains, body, steps)
        path = Path(tmp) / "in.bench"
        path.write_text(text)
        out = Path(tmp) / "callgrind.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                        str(LMP), "-in", str(path), "-log", "none", "-screen", "none",
                        "-nocite"], check=True, capture_output=True, cwd=tmp)
        summary = re.search(r"^summary:\s+(\d+)", out.read_text(), re.M)
        return int(summary.group(1)), count


def per_particle_step(body, steps, grains):
    """Instructions per particle-step: the run of `steps` less the same script's run 0."""
    start, count = instructions(body, 0, grains)
    end, _ = instructions(body, steps, grains)
    return (end - start) / (steps * count)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("grains", type=int, nargs="?", default=20000)
    parser.add_argument("steps", type=int, nargs="?", default=40)
    parser.add_argument("--only", help="comma-separated: floor,full (the 10^5-grain check)")
    args = parser.parse_args()
    _, count = scene.setup(args.grains)
    print(f"instructions per particle-step, {count} grains, {args.steps} steps, 2d "
          "(valgrind --tool=callgrind)")

    def line(name, body, floor):
        per = per_particle_step(body, args.steps, args.grains)
        floor = floor or per
        print(f"  {name:70s} {per:8.1f}   ratio to floor {per / floor:5.2f}", flush=True)
        return per

    cases = CASES
    if args.only:
        wanted = set(args.only.split(","))
        cases = {name: body for name, body in CASES.items()
                 if ("floor" in wanted and name.startswith("floor"))
                 or ("full" in wanted and name.startswith("full"))}
    floor = line(*next(iter(cases.items())), None)
    for name, body in list(cases.items())[1:]:
        line(name, body, floor)
    if args.only:
        return

    print("LAMMPS's own pair styles on the same grains (neighbor 0.5 = 1 d skin)")
    for name, body in REFERENCES.items():
        line(name, body, floor)
    print("neighbor skin (cm; d = 0.5)")
    for skin in SKINS:
        neighbor = f"neighbor {skin} bin\n"
        line(f"skin {skin}: floor + pair zero", neighbor + REFERENCES[next(iter(REFERENCES))],
             floor)
        line(f"skin {skin}: full model", neighbor + scene.FULL, floor)


if __name__ == "__main__":
    main()
