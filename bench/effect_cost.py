#!/usr/bin/env python3
"""Instructions per particle-step of each BEDLOAD effect against LAMMPS's floor (fix
nve/sphere plus fix gravity) on the same grains (bench/scene.py: grains saltating over
the regular bed), counted with valgrind --tool=callgrind (repeatable on a shared machine,
unlike wall-clock time). Each case runs 0 and STEPS steps; the difference divided by
STEPS * GRAINS is the cost per particle-step. The cases add one effect at a time.

Usage: /usr/bin/python3 bench/effect_cost.py [grains] [steps]
"""

import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "bench"))
import scene  # noqa: E402

LMP = REPO / "build" / "lmp_bedload"
GRAINS = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
STEPS = int(sys.argv[2]) if len(sys.argv) > 2 else 40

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


def instructions(body, steps):
    with tempfile.TemporaryDirectory() as tmp:
        text, count = scene.script(GRAINS, body, steps)
        path = Path(tmp) / "in.bench"
        path.write_text(text)
        out = Path(tmp) / "callgrind.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                        str(LMP), "-in", str(path), "-log", "none", "-screen", "none",
                        "-nocite"], check=True, capture_output=True, cwd=tmp)
        summary = re.search(r"^summary:\s+(\d+)", out.read_text(), re.M)
        return int(summary.group(1)), count


def main():
    _, count = scene.setup(GRAINS)
    print(f"instructions per particle-step, {count} grains, {STEPS} steps, 2d "
          "(valgrind --tool=callgrind)")
    floor = None
    for name, body in CASES.items():
        start, _ = instructions(body, 0)
        end, _ = instructions(body, STEPS)
        per = (end - start) / (STEPS * count)
        floor = floor or per
        print(f"  {name:70s} {per:8.1f}   ratio to floor {per / floor:5.2f}", flush=True)


if __name__ == "__main__":
    main()
